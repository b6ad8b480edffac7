"""What a run will cost before it starts: time and memory, from steps, bodies and samples.

The figures are measured on this project's 2-core machine by benchmarks/scale.py
(analysis.engines.scaling) on uniform steel chains of 32 to 100 000 beads, one MPI rank:

- reference: 1.5-4 ns per body and step (45-55 ns per step on 33 bodies, 0.4 ms on 100 001:
  the arrays leave the cache); ~1 kB per body for the model and its build.
- LAMMPS: 2.7-3.2 us per step on 33 bodies, 70-110 ns per body and step from 1000 to
  100 000 beads (pair granular ~60 %, the fixes ~20 %), modelled as 1 us + 80 ns per body;
  its own extras (render.EXTRAS: the wall force's running maximum, the energy rows, the
  progress file) are 6-9 % of a 33-body step (measured in instructions; 5-8 % in Loop
  time), where they were 20-32 % before they were made cheap (docs/performance.md);
  each dump frame ~3-4 us per body to write and ~6-7 us per body to read back
  (dumps.parse; a slim run's bodies, read without MDAnalysis, ~2 and ~0.7 us per written
  body: analysis.engines.lammps.Series); set-up ~0.2 s plus ~20 us per body (rendering the
  data file, read_data, neighbour lists). Two MPI ranks gave 0.3-1.5x the speed of one on this shared machine;
  the estimates assume one. Memory: ~50 MB for the process (the wheel's Python launcher
  and lmp), ~1 kB per atom, 8 bytes per step for the wall's running maximum (fix vector),
  and ~200 bytes per sampled value while the dumps are read (pandas and MDAnalysis
  tables). One atom type per contact law keeps LAMMPS' per-type-pair tables at a few
  types whatever the length (one type per body made them grow as N^2: 4.5 GB at 10 000
  beads, and 32 000 beads failed to allocate).

What a run writes, measured on seven paper and hard scenes (10 001 to 100 001 samples, the
LAMMPS dumps on two): signals.csv 13-22 bytes per value (numbers at %.17g and a comma; zeros
are short); trajectory.h5md 1.8-6.4 bytes per sampled value on the reference runs of every
paper scene and hard case (1001 to 10 001 samples; benchmarks/trajectory_size.py --all: H5MD
with shuffle and deflate, analysis.engines.trajectory; open contacts write zeros that compress
to almost nothing, so the precompressed chains, always in contact, write the most); LAMMPS'
atoms and contacts dumps, text at %.17g, 35-38 bytes per sampled value (on disk until they
are read back; kept with --keep-dumps).

The estimates are rough (a factor of 2) and exist to refuse runs that could never finish or
fit, not to time them.
"""

from analysis.setup.scenes import Scene

CHUNK_VALUES = 2**23  # analysis.engines.reference.CHUNK_VALUES (cost is imported without numba)

REFERENCE_NS_PER_BODY_STEP = 3.0
REFERENCE_BYTES_PER_BODY = 1000.0
LAMMPS_NS_PER_STEP = 1000.0
LAMMPS_NS_PER_BODY_STEP = 80.0
LAMMPS_NS_PER_BODY_FRAME = 4000.0 + 7000.0  # write the dump frame, then read it back
LAMMPS_SETUP_S = 0.2
LAMMPS_SETUP_NS_PER_BODY = 20_000.0
LAMMPS_BASE_BYTES = 50e6
LAMMPS_BYTES_PER_BODY = 1000.0
LAMMPS_BYTES_PER_STEP = 8.0            # the running maximum of the wall force, every step
LAMMPS_BYTES_PER_SAMPLED_VALUE = 200.0  # reading the dumps
BYTES_PER_VALUE = 8 * 4                 # each sampled float64, held ~4 times (arrays, tables, CSV)
# Written: the upper ends of the measurements above, so that the output is not underestimated
CSV_BYTES_PER_VALUE = 22.0
TRAJECTORY_BYTES_PER_VALUE = 6.4
DUMP_BYTES_PER_VALUE = 38.0


def samples(scene: Scene) -> int:
    return scene.run.steps // scene.run.steps_per_output + 1


def sampled_values(scene: Scene) -> int:
    """The trajectory's numbers: each sample's z and v of every body, contact forces, wall."""
    return samples(scene) * (3 * (scene.bead_count + 1) + 1)


def signal_values(scene: Scene) -> int:
    """The signals table's numbers: each sample's time, wall, sensors, the four energies
    (kinetic, elastic, potential, total), one per section, and with damping the dissipated
    energy and the balance (analysis.measure.observables.signals)."""
    energies = 4 + len(scene.chain) + (2 if scene.dissipation is not None else 0)
    return samples(scene) * (2 + len(scene.sensors) + energies)


def seconds(scene: Scene, engine: str, written: int | None = None) -> float:
    """Estimated run time (s), from the scene alone (before its model is built); a LAMMPS
    run that writes only written bodies' series (a slim run) pays the dumps for those."""
    steps, n = scene.run.steps, scene.bead_count + 1
    if engine == "reference":
        return steps * n * REFERENCE_NS_PER_BODY_STEP * 1e-9
    return (LAMMPS_SETUP_S + n * LAMMPS_SETUP_NS_PER_BODY * 1e-9
            + steps * (LAMMPS_NS_PER_STEP + n * LAMMPS_NS_PER_BODY_STEP) * 1e-9
            + samples(scene) * (n if written is None else written) * LAMMPS_NS_PER_BODY_FRAME
            * 1e-9)


def memory_bytes(scene: Scene, engine: str, keep_trajectory: bool = True) -> float:
    """Estimated memory (bytes), from the scene alone (before its model is built). Without
    the trajectory kept (the reference reduced to signals as it goes) the samples of every
    body are held one chunk at a time (reference.CHUNK_VALUES) and the signals table per
    sample: memory follows the output."""
    n = scene.bead_count + 1
    values = sampled_values(scene)
    if engine == "reference" and not keep_trajectory:
        values = min(values, CHUNK_VALUES) + signal_values(scene)
    held = values * BYTES_PER_VALUE + n * REFERENCE_BYTES_PER_BODY
    if engine == "reference":
        return held
    wall = LAMMPS_BYTES_PER_STEP * scene.run.steps if scene.wall is not None else 0.0
    return (held + LAMMPS_BASE_BYTES + n * LAMMPS_BYTES_PER_BODY + wall
            + values * LAMMPS_BYTES_PER_SAMPLED_VALUE)


def output_bytes(scene: Scene, engine: str, keep_trajectory: bool = True) -> float:
    """Estimated bytes a run writes (from the scene alone): signals.csv, trajectory.h5md
    (unless the trajectory is not kept), and LAMMPS' dumps, on disk until they are read."""
    written = signal_values(scene) * CSV_BYTES_PER_VALUE
    if keep_trajectory:
        written += sampled_values(scene) * TRAJECTORY_BYTES_PER_VALUE
    if engine == "lammps":
        written += sampled_values(scene) * DUMP_BYTES_PER_VALUE
    return written
