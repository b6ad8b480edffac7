"""What a run will cost before it starts: time and memory, from steps, bodies and samples.

Per-step costs measured on this project's 2-core machine (benchmarks/reference_step.py,
README "Speed"): the reference about 70 ns per step on 33 bodies, i.e. ~2.2 ns per body and
step; LAMMPS about 3 us per step on the same chain plus its dumps. The estimates are rough
(a factor of 2) and exist to refuse runs that could never finish or fit, not to time them.
"""

from analysis.setup.scenes import Scene

REFERENCE_NS_PER_BODY_STEP = 2.2
LAMMPS_NS_PER_STEP = 3000.0
LAMMPS_NS_PER_BODY_STEP = 20.0
LAMMPS_BYTES_PER_TYPE_PAIR = 45.0  # per-type-pair tables: one type per body (4.5 GB at 1e4)
BYTES_PER_VALUE = 8 * 4            # each sampled float64, held ~4 times (arrays, tables, CSV)


def samples(scene: Scene) -> int:
    return scene.run.steps // scene.run.steps_per_output + 1


def seconds(scene: Scene, engine: str) -> float:
    """Estimated run time (s), from the scene alone (before its model is built)."""
    steps, n = scene.run.steps, scene.bead_count + 1
    if engine == "reference":
        return steps * n * REFERENCE_NS_PER_BODY_STEP * 1e-9
    return steps * (LAMMPS_NS_PER_STEP + n * LAMMPS_NS_PER_BODY_STEP) * 1e-9


def memory_bytes(scene: Scene, engine: str) -> float:
    """Estimated memory (bytes), from the scene alone (before its model is built)."""
    n = scene.bead_count + 1
    sampled = samples(scene) * (3 * n + 1) * BYTES_PER_VALUE  # z, v, contact forces, wall
    return sampled + (n * n * LAMMPS_BYTES_PER_TYPE_PAIR if engine == "lammps" else 0.0)
