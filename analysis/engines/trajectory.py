"""The Trajectory both engines produce, from which every observable is computed, and its file.

The file is H5MD 1.1 (https://www.nongnu.org/h5md/h5md.html) on HDF5, written with h5py;
any HDF5 tool reads it, and MDAnalysis' H5MD reader once told the metre (docs/formats.md).
SI units, each in its dataset's ``unit`` attribute (H5MD's units module). The chain is 1-D:
x = y = 0 and z up, the wall at z = 0.

    /h5md                          version [1, 1]; author (name), creator (name, version);
                                   modules/units (system SI), modules/granular_containers
                                   (version [FORMAT_VERSION, 0]: this project's layout)
    /particles/chain               the bodies: index 0 the striker, index b bead b
        box                        dimension 3, boundary [none, none, none]; no edges
        position/value             (n_samples, n_bodies, 3) m, the centres (x = y = 0)
        position/step, time        (n_samples,) the step of each sample, t in s
        velocity/value             (n_samples, n_bodies, 3) m s-1 (vx = vy = 0)
        mass, radius               (n_bodies,) kg, m (the contact radius: the striker's tip)
        species                    (n_bodies,) integers: index into its attribute materials
    /connectivity/contacts         (n_contacts, 2): contact c joins body c and body c + 1
    /observables/contact_force     (n_samples, n_contacts) N, compressive-positive
    /observables/wall_force        (n_samples,) N, on the wall; zeros without a wall
    /observables/dissipated_energy (n_samples,) J, only where the engine integrated it
    /parameters                    scene (its name), engine, integrator, timestep (s), steps,
                                   wall_clock (s), wall_force_max (N), wall_force_max_time (s)

Every time-dependent element shares position's step and time (hard links). Sampled
values are float64, written losslessly with HDF5's shuffle and deflate filters, in the
chunks chunk_shape() gives: on chains of up to SERIES_COLUMNS bodies each body's (or
contact's) series in chunks of SERIES samples, whole samples beyond. Reading one sample
inflates one chunk per body (or contact) of each element, or one per element, not the file."""

import getpass
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from analysis.errors import InputError

if TYPE_CHECKING:
    from analysis.model.chain import ChainModel


@dataclass(frozen=True, eq=False)
class Trajectory:
    """Samples at t = 0, dt_out, 2 dt_out, ..., duration (body 0 = striker, body b = bead b).

    Contact c joins body c and body c+1; its force is compressive-positive (contacts carry
    no tension). ``wall_force_N`` is the force the bottom bead exerts on the wall, zeros when
    the scene has no wall."""

    engine: str
    time_s: np.ndarray            # (n_samples,)
    position_m: np.ndarray        # (n_samples, n_bodies) z of the centres
    velocity_m_s: np.ndarray      # (n_samples, n_bodies) vz
    contact_force_N: np.ndarray   # (n_samples, n_contacts)
    wall_force_N: np.ndarray      # (n_samples,)
    timestep_s: float
    steps: int
    wall_clock_s: float           # s integrating: the compiled loop (reference), Loop time (LAMMPS)
    # The largest wall force over every step (not only the samples), tracked inside the
    # engine's loop, and when: the wall peak does not depend on the output interval.
    wall_force_max_N: float
    wall_force_max_time_s: float
    integrator: str = "verlet"    # a name of INTEGRATORS
    # (n_samples,) J, the energy the contacts' damping has dissipated since t = 0, integrated
    # in the engine's loop; None when the engine does not integrate it (elastic contacts, LAMMPS)
    dissipated_J: np.ndarray | None = None

    def rows(self, index) -> "Trajectory":
        """The same run restricted to the samples index (a slice or an index array). The
        wall force's maximum stays the whole run's (it is not a property of the samples)."""
        return replace(self, time_s=self.time_s[index], position_m=self.position_m[index],
                       velocity_m_s=self.velocity_m_s[index],
                       contact_force_N=self.contact_force_N[index],
                       wall_force_N=self.wall_force_N[index],
                       dissipated_J=None if self.dissipated_J is None else self.dissipated_J[index])

    def save(self, path, model: "ChainModel") -> None:
        """Write the H5MD file (the module's docstring gives its layout) of this run of
        model (its masses, radii and materials are the file's topology). Trajectory.load
        reads it back bit for bit."""
        import h5py
        with h5py.File(path, "w", libver=LIBVER) as f:
            _write_metadata(f)
            _write_topology(f, model)
            clock = None  # the first element's step and time, which the others link to
            for name, (element, unit) in SAMPLED.items():
                value = getattr(self, name)
                if value is None:  # a series the engine does not give: absent
                    continue
                group = f.create_group(element)
                if clock is None:
                    _unit(_sampled(group, "time", self.time_s), "s")
                    _sampled(group, "step", _steps(self.time_s, self.timestep_s))
                    clock = group
                else:
                    group["time"], group["step"] = clock["time"], clock["step"]  # hard links
                _unit(_sampled(group, "value", value, vector=element.startswith(CHAIN)), unit)
            parameters = f.create_group("parameters")
            parameters["scene"] = model.scene.name
            for name, (dataset, unit) in SCALARS.items():
                parameters[dataset] = getattr(self, name)
                if unit:
                    _unit(parameters[dataset], unit)

    @classmethod
    def load(cls, path) -> "Trajectory":
        """The trajectory save wrote, exactly (float64). A file that is not one (an .npz
        of a version before H5MD, a newer layout) is refused in one line."""
        import h5py
        if not Path(path).is_file():
            raise InputError(path, "", "no such file", "run the step that writes it (simulate, "
                             "integrate, parse or the pipeline)")
        try:
            f = h5py.File(path, "r")
        except OSError as exc:  # not HDF5 (an .npz of a version before H5MD), or unreadable
            raise InputError(path, "", f"cannot be read as HDF5 ({exc})", REWRITE) from None
        with f:
            _check_layout(f, path)
            found = {}
            try:
                for name, (element, _) in SAMPLED.items():
                    if element in f:
                        value = f[f"{element}/value"]
                        found[name] = value[:, :, 2] if value.ndim == 3 else value[()]
                found["time_s"] = f[f"{SAMPLED['position_m'][0]}/time"][()]
                for name, (dataset, _) in SCALARS.items():
                    value = f["parameters"][dataset]
                    found[name] = (value.asstr()[()] if h5py.check_string_dtype(value.dtype)
                                   else value[()].item())
            except KeyError as exc:  # a damaged file: an object of the layout missing
                raise InputError(path, "", f"an object of the layout is missing ({exc})",
                                 REWRITE) from None
        return cls(**found)


H5MD_VERSION = (1, 1)
# This project's layout, declared as an H5MD module (/h5md/modules/granular_containers):
# its major version changes when a reader of the old one could not read the new one.
MODULE, FORMAT_VERSION = "granular_containers", 1
CREATOR = "granular-containers"
CHAIN = "particles/chain"
# Each sampled field of Trajectory: its H5MD element and unit (H5MD's units module).
SAMPLED = {
    "position_m": (f"{CHAIN}/position", "m"),
    "velocity_m_s": (f"{CHAIN}/velocity", "m s-1"),
    "contact_force_N": ("observables/contact_force", "N"),
    "wall_force_N": ("observables/wall_force", "N"),
    "dissipated_J": ("observables/dissipated_energy", "J"),
}
# Each scalar field: its dataset in /parameters and unit (None: a name or a count).
SCALARS = {
    "engine": ("engine", None),
    "integrator": ("integrator", None),
    "timestep_s": ("timestep", "s"),
    "steps": ("steps", None),
    "wall_clock_s": ("wall_clock", "s"),
    "wall_force_max_N": ("wall_force_max", "N"),
    "wall_force_max_time_s": ("wall_force_max_time", "s"),
}
# Chunks (chunk_shape()): a body's consecutive samples deflate smaller than a sample's
# bodies side by side, each series being smooth in time: on the paper scenes, whole samples
# in chunks of CHUNK_VALUES values make files 2-20 % larger, 5-25 % in chunks of SERIES
# values (benchmarks/trajectory_size.py --layouts). So a series is stored in chunks of
# SERIES samples (8 KiB) while a sample's read touches at most SERIES_COLUMNS of them; a
# longer chain in chunks of whole samples, about CHUNK_VALUES values each. Deflate at zlib's
# default level (9 is 0.2-0.5 % smaller and up to 3x slower to write).
SERIES, SERIES_COLUMNS, CHUNK_VALUES = 1024, 256, 2**15
DEFLATE_LEVEL = 6
# HDF5's file format of 1.10 (2016), read by any HDF5 since: its chunk indexes and object
# headers save ~15 kB a file over the earliest format (a fifth of a 1000-sample chain's file).
LIBVER = ("v110", "v110")
REWRITE = ("rerun the step that wrote it (trajectories before H5MD were .npz files: the "
           "pipeline rewrites them)")


def _write_metadata(f) -> None:
    """/h5md: the H5MD version, author and creator, and the modules the file follows."""
    from analysis.provenance import package_version
    h5md = f.create_group("h5md")
    h5md.attrs["version"] = np.array(H5MD_VERSION, np.int32)
    h5md.create_group("author").attrs["name"] = _fixed(_user())
    creator = h5md.create_group("creator")
    creator.attrs["name"] = _fixed(CREATOR)
    creator.attrs["version"] = _fixed(package_version() or "unknown")
    units = h5md.create_group("modules/units")
    units.attrs["version"] = np.array((1, 0), np.int32)
    units.attrs["system"] = "SI"
    h5md.create_group(f"modules/{MODULE}").attrs["version"] = np.array((FORMAT_VERSION, 0),
                                                                       np.int32)


def _write_topology(f, model: "ChainModel") -> None:
    """The bodies' time-independent elements (box, mass, radius, species) and the contacts."""
    chain = f.create_group(CHAIN)
    box = chain.create_group("box")
    box.attrs["dimension"] = np.int32(3)
    box.attrs["boundary"] = np.array([b"none"] * 3)  # not periodic (the wall is a contact)
    _unit(chain.create_dataset("mass", data=model.mass), "kg")
    _unit(chain.create_dataset("radius", data=model.radius), "m")
    names = sorted(set(model.material))
    species = chain.create_dataset(
        "species", data=np.array([names.index(m) for m in model.material], np.int32))
    species.attrs["materials"] = np.array([n.encode() for n in names])
    above = np.arange(model.n_bodies - 1, dtype=np.int32)
    contacts = f.create_dataset("connectivity/contacts", data=np.stack([above, above + 1], 1))
    contacts.attrs["particles_group"] = chain.ref


def _check_layout(f, path) -> None:
    """Refuse, in one line, an HDF5 file that is not a trajectory of this layout."""
    module = f.get(f"h5md/modules/{MODULE}")
    if module is None:
        raise InputError(path, f"/h5md/modules/{MODULE}", "missing: not a trajectory written "
                         "by granular-containers", REWRITE)
    major = int(module.attrs["version"][0])
    if major != FORMAT_VERSION:
        raise InputError(path, f"/h5md/modules/{MODULE}", f"layout version {major}, this "
                         f"version reads {FORMAT_VERSION}", REWRITE)


def _sampled(group, name: str, value: np.ndarray, vector: bool = False):
    """group[name]: samples (along the first axis), shuffled and deflated in chunks of
    chunk_shape(); when vector, as a 3-vector per body whose x = y = 0 are left unwritten
    (HDF5 stores no chunk of them and reads its fill value, 0)."""
    shape = (*value.shape, 3) if vector else value.shape
    chunks = chunk_shape(value.shape) + ((1,) if vector else ())
    dataset = group.create_dataset(name, shape=shape, dtype=value.dtype, chunks=chunks,
                                   shuffle=True, compression="gzip",
                                   compression_opts=DEFLATE_LEVEL, fillvalue=0)
    if vector:
        dataset[..., 2] = value
    else:
        dataset[...] = value
    return dataset


def chunk_shape(shape: tuple[int, ...]) -> tuple[int, ...]:
    """The chunk shape of samples of this shape, (samples,) or (samples, columns): one
    column's SERIES samples while there are at most SERIES_COLUMNS columns, else whole
    samples, about CHUNK_VALUES values."""
    samples = max(1, shape[0])
    if len(shape) == 1:
        return (min(samples, SERIES),)
    columns = max(1, shape[1])
    if columns <= SERIES_COLUMNS:
        return (min(samples, SERIES), 1)
    return (max(1, min(samples, CHUNK_VALUES // columns)), columns)


def _steps(time_s: np.ndarray, timestep_s: float) -> np.ndarray:
    """Each sample's step number, as H5MD's integer step: t / dt (for the adaptive
    integrator, whose steps vary, the mean step)."""
    return np.rint(np.asarray(time_s) / timestep_s).astype(np.int64)


def _unit(dataset, unit: str):
    """The unit attribute as H5MD's units module defines it: a variable-length ASCII string."""
    import h5py
    dataset.attrs.create("unit", unit, dtype=h5py.string_dtype("ascii"))
    return dataset


def _fixed(text: str) -> np.bytes_:
    """A fixed-length string attribute (H5MD's author and creator fields)."""
    return np.bytes_(text.encode())


def _user() -> str:
    """The author: the login name of whoever ran it (H5MD asks for a real name, which the
    system does not reliably know)."""
    try:
        return getpass.getuser()
    except (KeyError, OSError):  # no login name (a container without a passwd entry)
        return "unknown"
