"""Reading a finished LAMMPS run (dumps and log) into the shared Trajectory, at full precision.

- The per-atom dump is read with MDAnalysis' DumpReader. It stores positions, velocities
  and forces as float32, so the full-precision z and vz are dumped again as per-atom
  variables (v_z_full, v_vz_full) and read through ``additional_columns``, which stay
  float64; the wall's force on the bottom bead (fix wall/gran ... contacts, column 4 = fz)
  likewise. ``convert_units=False``: the dump is in SI and MDAnalysis must not rescale it.
- The per-contact dump (compute pair/local force + property/local patom1 patom2, dump
  local): each frame's rows found from its header, all parsed at once into a pandas table.
  Its rows are unordered; they are joined on the atom ids.
  Contact c joins atoms c+1 and c+2 (bodies c and c+1); a contact not listed carries 0.
- The wall force's running maximum over every step, and its step, are in the log: the wall
  block (templates/effects/wall.lmp.j2) tracks them inside the run and prints them at its
  last step. Without a wall both are 0 (the force on a missing wall is 0 at every step).
- A slim run's dumps (analysis.engines.lammps.Series) hold only its bodies' rows (id, z, vz,
  wall force) and their contacts. Its frames all have the same rows, so its per-atom dump is
  written without frame headers and read as one table (no MDAnalysis, which needs x, y, z and
  is most of the time a full run's reading takes); its steps are the per-contact dump's. The
  bodies and contacts not written are NaN.
- Numbers are parsed by pandas' C reader, whose float converter is fast_float's (pandas >= 3.1;
  pandas-dev/pandas#64432): correctly rounded, so every %.17g double comes back bit for bit,
  at about 3x the speed of numpy's text parser.
"""

import io
import re
import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd
from MDAnalysis.coordinates.LAMMPS import DumpReader

from analysis import paths, progress
from analysis.engines.lammps import WALL_COLUMN, WALL_MAX_TAG, Series, atom_id, spread
from analysis.engines.trajectory import Trajectory
from analysis.errors import EngineError
from analysis.model.chain import ChainModel

# MDAnalysis warns on every dump it opens (it has no dt; the steps give the times): read
# from several threads at once (ensembles), a per-call filter would race, so one filter here
warnings.filterwarnings("ignore", message="Reader has no dt information")


def read_atoms(path, n_bodies: int, has_wall: bool, on_frame: Callable[[], None] | None = None):
    """Steps, z (m), vz (m/s) and wall force (N) per frame from the per-atom dump;
    on_frame() after each frame."""
    columns = ["v_z_full", "v_vz_full"] + ([WALL_COLUMN] if has_wall else [])
    reader = DumpReader(str(path), additional_columns=columns, convert_units=False)
    if reader.n_atoms != n_bodies:
        raise EngineError(f"{path}: {reader.n_atoms} atoms, the model has {n_bodies}")
    steps, z, vz, wall = [], [], [], []
    for ts in reader:
        steps.append(int(ts.data["step"]))
        z.append(np.asarray(ts.data["v_z_full"], dtype=float))
        vz.append(np.asarray(ts.data["v_vz_full"], dtype=float))
        wall.append(float(ts.data[WALL_COLUMN][-1]) if has_wall else 0.0)
        if on_frame is not None:
            on_frame()
    reader.close()
    return np.array(steps), np.array(z), np.array(vz), np.array(wall)


def read_written_atoms(path, series: Series, has_wall: bool, frames: int):
    """z (m), vz (m/s) (the bodies not written NaN) and wall force (N) per frame from a slim
    run's per-atom dump of that many frames (no frame headers; rows id, z, vz[, wall force]
    of series.bodies, by id)."""
    rows, columns = len(series.bodies), 3 + has_wall
    table = _table(path, path, columns)
    if table.shape[0] != frames * rows:
        raise EngineError(f"{path}: {table.shape[0]} rows, not the {frames} frames of the "
                          f"{rows} atoms the slim run writes")
    table = table.reshape(frames, rows, columns)
    ids = [atom_id(b) for b in series.bodies]
    if not (table[:, :, 0] == ids).all():
        raise EngineError(f"{path}: its rows are not atoms {ids} in order")
    z, vz = (spread(table[:, :, i], series.bodies, series.n_bodies) for i in (1, 2))
    wall = table[:, -1, 3] if has_wall else np.zeros(frames)
    return z, vz, wall


LOCAL_HEADER = 9  # lines before a frame's rows in a 'dump local' file: ITEM: TIMESTEP ... ITEM: ENTRIES
NAN_TEXT = ["nan", "-nan"]  # how C's printf writes a NaN (inf and -inf are numbers to the parser)


def _table(path, source, columns: int) -> np.ndarray:
    """(rows, columns) numbers of source (a path, or a text stream of path's rows), rows of
    whitespace-separated numbers; EngineError naming path unless every row has columns
    numbers. Only C's words for NaN are NaN: a missing number is an error, not a NaN."""
    try:
        return pd.read_csv(source, sep=r"\s+", header=None, names=range(columns), dtype=float,
                           keep_default_na=False, na_values=NAN_TEXT).to_numpy()
    except pd.errors.EmptyDataError:
        return np.empty((0, columns))
    except (ValueError, pd.errors.ParserError) as exc:  # text, a row short or long
        raise EngineError(f"{path}: rows that are not {columns} numbers each "
                          f"({str(exc).strip().splitlines()[-1]})") from None


def read_contacts(path) -> tuple[np.ndarray, pd.DataFrame]:
    """The steps of a 'dump local' file's frames, and its long table (step, atom_1, atom_2,
    force_N), each frame's rows found from its header (its step and number of entries) and
    all parsed at once."""
    lines = np.array(Path(path).read_text().splitlines(), dtype=object)
    starts = np.flatnonzero(lines == "ITEM: TIMESTEP")
    heads = starts + LOCAL_HEADER - 1
    if (not starts.size or heads[-1] >= lines.size
            or any(lines[starts + 2] != "ITEM: NUMBER OF ENTRIES")
            or not all(line.startswith("ITEM: ENTRIES") for line in lines[heads])):
        raise EngineError(f"{path}: not the frames of a LAMMPS 'dump local' file")
    steps, counts = lines[starts + 1].astype(int), lines[starts + 3].astype(int)
    before = np.cumsum(counts) - counts  # the rows of the frames before each
    rows = np.repeat(heads + 1 - before, counts) + np.arange(counts.sum())
    if rows.size and rows[-1] >= lines.size:
        raise EngineError(f"{path}: its last frame ends before its {counts[-1]} entries")
    values = _table(path, io.StringIO("\n".join(lines[rows])), 3)
    return steps, pd.DataFrame({"step": np.repeat(steps, counts),
                                "atom_1": values[:, 0].astype(int),
                                "atom_2": values[:, 1].astype(int), "force_N": values[:, 2]})


def contact_matrix(table: pd.DataFrame, steps: np.ndarray, n_bodies: int) -> np.ndarray:
    """(n_samples, n_contacts) compressive force of contact c = atoms (c+1, c+2)."""
    lo = table[["atom_1", "atom_2"]].min(axis=1)
    hi = table[["atom_1", "atom_2"]].max(axis=1)
    far = (hi - lo != 1) & (table["force_N"] != 0.0)
    if far.any():
        row = table[far].iloc[0]
        raise EngineError(f"atoms {row.atom_1} and {row.atom_2} are in contact at step "
                          f"{row.step} but are not neighbours in the chain")
    frame = pd.Series(np.arange(steps.size), index=steps)
    out = np.zeros((steps.size, n_bodies - 1))
    adjacent = (hi - lo) == 1
    out[frame.loc[table["step"][adjacent]].to_numpy(),
        (lo[adjacent] - 1).to_numpy()] = table["force_N"][adjacent].to_numpy()
    return out


def read(model: ChainModel, atoms_path, contacts_path, wall_clock_s: float,
         wall_max: tuple[float, int], series: Series | None = None) -> Trajectory:
    """The Trajectory of the dumps (of a slim run's, given its series); wall_max = (largest
    wall force over every step (N), the step it came at), from ``wall_force_max``. A
    progress bar on a terminal: two reads per frame (the per-atom and the per-contact dump)."""
    run = model.scene.run
    frames = run.steps // run.steps_per_output + 1
    has_wall = model.wall is not None
    expected = np.arange(0, run.steps + 1, run.steps_per_output)
    with progress.bar(2 * frames, f"reading {model.scene.name}'s dumps", "frame") as shown:
        if series is None:
            steps, z, vz, wall = read_atoms(atoms_path, model.n_bodies, has_wall, shown.update)
            _check_steps(atoms_path, steps, expected)
        else:
            z, vz, wall = read_written_atoms(atoms_path, series, has_wall, frames)
            shown.update(frames)
        steps, table = read_contacts(contacts_path)
        _check_steps(contacts_path, steps, expected)
        shown.update(frames)
    forces = contact_matrix(table, steps, model.n_bodies)
    if series is not None:  # the contacts not written NaN, as the bodies
        forces = spread(forces[:, list(series.contacts)], series.contacts, model.n_bodies - 1)
    return Trajectory(engine="lammps", time_s=expected * run.timestep, position_m=z,
                      velocity_m_s=vz, contact_force_N=forces, wall_force_N=wall,
                      timestep_s=run.timestep, steps=run.steps, wall_clock_s=wall_clock_s,
                      wall_force_max_N=wall_max[0],
                      wall_force_max_time_s=wall_max[1] * run.timestep)


def _check_steps(path, steps: np.ndarray, expected: np.ndarray) -> None:
    """EngineError unless a dump's frames are at the expected steps."""
    if not np.array_equal(steps, expected):
        raise EngineError(f"{path}: dumped steps {steps[:3]}...{steps[-1:]} are not "
                          f"{', '.join(map(str, expected[:2]))}, ..., {expected[-1]}")


def loop_time(log_path: Path) -> float:
    """The 'Loop time' of the run (s) that LAMMPS wrote in its log: integration and dumps."""
    loop = re.search(r"Loop time of ([0-9.eE+-]+)", Path(log_path).read_text())
    if loop is None:
        raise EngineError(f"LAMMPS finished without a 'Loop time' line in {log_path}")
    return float(loop.group(1))


_WALL_MAX = re.compile(rf"^{WALL_MAX_TAG} (\S+) at_step (\d+) step (\d+)$", re.MULTILINE)


def wall_force_max(log_path: Path, steps: int) -> tuple[float, int]:
    """(largest wall force over every step (N), its step) from the line the wall block
    prints at the run's last step."""
    found = _WALL_MAX.findall(Path(log_path).read_text())
    if not found or int(found[-1][2]) != steps:
        raise EngineError(f"{log_path}: no '{WALL_MAX_TAG}' line printed at the last step "
                          f"({steps}): the wall force's running maximum is missing")
    force, step, _ = found[-1]
    return float(force), int(step)


def parse(model: ChainModel, workdir: Path, series: Series | None = None) -> Trajectory:
    """The Trajectory of a finished run in workdir (a slim run's, given its series: read);
    wall_clock_s is LAMMPS' own Loop time."""
    workdir = Path(workdir)
    log = workdir / paths.LAMMPS_LOG
    wall_max = (wall_force_max(log, model.scene.run.steps) if model.wall is not None
                else (0.0, 0))
    return read(model, workdir / paths.ATOMS_DUMP, workdir / paths.CONTACTS_DUMP,
                wall_clock_s=loop_time(log), wall_max=wall_max, series=series)


def _thermo_rows(log_text: str) -> tuple[list[str], list[list[float]]]:
    """(column names, rows) of the thermo output in a log (templates/chain.lmp.j2's
    thermo_style: step, time, energies, the largest contact force)."""
    names, rows, table = [], [], []
    for line in log_text.splitlines():
        words = line.split()
        if words[:1] == ["Step"]:
            table = [w.lower() for w in words]
        elif words[:2] == ["Loop", "time"]:
            table = []
        elif table and len(words) == len(table):
            try:  # other lines (fix print's) come between the rows
                rows.append([float(w) for w in words])
                names = table
            except ValueError:
                pass
    return names, rows


def thermo(log_path: Path) -> pd.DataFrame:
    """The run's thermo table from its log (templates/chain.lmp.j2: step, time, c_kinetic,
    v_elastic, v_potential, v_total (J), v_largest_contact (N))."""
    names, rows = _thermo_rows(Path(log_path).read_text())
    if not rows:
        raise EngineError(f"{log_path}: no thermo output")
    return pd.DataFrame(rows, columns=names)
