"""The Trajectory both engines produce, and from which every observable is computed."""

import zipfile
from dataclasses import dataclass, fields, replace

import numpy as np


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

    def save(self, path) -> None:
        """An .npz: the scalars as plain arrays, each sampled float array as pack() gives it
        (member ``<name>.packed.npy``, shape in ``<name>.shape.npy``), deflated at level 6.
        Read it with Trajectory.load. Lossless, and 20 % smaller than the plain arrays: the
        low bytes of a float64 sample are noise that nothing compresses, its high bytes
        (sign, exponent, leading mantissa) repeat from one sample to the next."""
        with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED, compresslevel=6) as zf:
            def put(name, array):
                with zf.open(f"{name}.npy", "w", force_zip64=True) as member:
                    np.lib.format.write_array(member, np.asarray(array), allow_pickle=False)
            for f in fields(self):
                value = getattr(self, f.name)
                if value is None:  # an optional series the engine did not give: absent
                    continue
                if f.type is not str and f.type is not float and f.type is not int:
                    put(f"{f.name}.packed", pack(value))
                    put(f"{f.name}.shape", np.array(value.shape, dtype=np.int64))
                else:
                    put(f.name, value)

    @classmethod
    def load(cls, path) -> "Trajectory":
        """The trajectory save wrote (or an .npz of plain arrays, one per field)."""
        with np.load(path) as data:
            def get(f):
                if f.type in (str, float, int):  # 0-d arrays -> str, float, int
                    return f.type(data[f.name])
                if f"{f.name}.packed" in data:
                    return unpack(data[f"{f.name}.packed"], tuple(data[f"{f.name}.shape"]))
                return data[f.name]
            present = {name.split(".")[0] for name in data.files}
            return cls(**{f.name: get(f) for f in fields(cls) if f.name in present})


def pack(array: np.ndarray) -> np.ndarray:
    """A float64 array (samples along its first axis) as bytes that deflate well, exactly
    recoverable by unpack: each sample's 64-bit pattern XOR the previous sample's (equal
    high bytes become zeros), then the bytes grouped by significance (all most significant
    bytes first, ...): the 8 x size uint8 array of the 'shuffle' filter of HDF5 and Blosc."""
    bits = np.ascontiguousarray(array, dtype=np.float64).view(np.uint64).copy()
    if bits.ndim and bits.shape[0] > 1:
        bits[1:] ^= bits[:-1].copy()
    return np.ascontiguousarray(bits.reshape(-1).view(np.uint8).reshape(-1, 8).T)


def unpack(packed: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """The float64 array of that shape that pack turned into packed."""
    bits = np.ascontiguousarray(packed.T).view(np.uint64).reshape(shape)
    if bits.ndim and bits.shape[0] > 1:
        bits = np.bitwise_xor.accumulate(bits, axis=0)
    return bits.view(np.float64)
