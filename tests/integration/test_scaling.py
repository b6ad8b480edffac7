"""Cost and scale measured in a process of their own: the reference's measurement, and in
LAMMPS a 10 000-bead chain fits in memory and cost.py's estimates bound what it takes (the
chains and the log parsers: tests/unit/test_scaling.py)."""

import pytest

from analysis import paths
from analysis.engines import cost, scaling
from analysis.engines.lammps import WALL_MAX_TAG
from analysis.errors import EngineError


@pytest.mark.lammps
def test_lammps_long_chain_fits_and_estimates_hold(tmp_path):
    """10 000 beads, 200 steps, 5 dump frames: LAMMPS needs little memory now (one type per
    body took 4.5 GB), and cost.py's estimates bound what was measured."""
    scene = scaling.uniform_chain(10_000, steps=200, output_every=50)
    measured = scaling.measure_lammps(scene, tmp_path, parse=True)
    assert measured.outputs == 5 and measured.dump_bytes > 5 * 10_001 * 80  # ~100 B per atom
    # 500 MB: measured ~130 MB (process tree); the old per-type-pair tables alone were 4.5 GB.
    assert measured.peak_rss < 500e6
    # The memory estimate is an upper bound within ~3x of LAMMPS' peak (it also counts
    # reading the dumps back, which runs after LAMMPS has ended).
    assert measured.peak_rss < cost.memory_bytes(scene, "lammps") < 3 * measured.peak_rss
    # Time within 4x either way: the estimate is meant to be right to ~2x, and a shared
    # 2-core machine can slow one run by another 2x.
    took = measured.loop_s + measured.setup_s + measured.render_s + measured.parse_s
    assert took / 4 < cost.seconds(scene, "lammps") < took * 4


@pytest.mark.lammps
def test_lammps_measured_with_and_without_its_extras(tmp_path):
    """benchmarks/scale.py's extras share: a timing run without LAMMPS' own extras has no
    running maximum and no progress file; with them (the default) it has both."""
    scene = scaling.uniform_chain(32, steps=1000)
    full = scaling.measure_lammps(scene, tmp_path / "full", dumps=False)
    assert full.extras == "wall_max+energy+progress"
    assert (tmp_path / "full" / paths.LAMMPS_PROGRESS).is_file()
    assert WALL_MAX_TAG in (tmp_path / "full" / paths.LAMMPS_LOG).read_text()
    plain = scaling.measure_lammps(scene, tmp_path / "plain", dumps=False, extras=())
    assert plain.extras == "" and plain.steps == full.steps
    assert not (tmp_path / "plain" / paths.LAMMPS_PROGRESS).exists()
    assert WALL_MAX_TAG not in (tmp_path / "plain" / paths.LAMMPS_LOG).read_text()


@pytest.mark.slow
def test_reference_measurement():
    measured = scaling.measure_reference(scaling.uniform_chain(100, steps=10_000))
    assert (measured.engine, measured.n_bodies, measured.steps, measured.outputs) == (
        "reference", 101, 10_000, 2)
    assert measured.loop_s > 0 and measured.peak_rss >= measured.base_rss > 0


@pytest.mark.slow
def test_one_worker_gives_each_run_its_own_peak_and_survives_a_failure():
    """Several reference measurements in one process (ReferenceWorker): each run's peak is its
    own (a high-water mark would only grow), and a failed run is one EngineError naming the
    scene with the worker's last error line, after which a fresh process takes the next."""
    big, small = scaling.uniform_chain(100_000, steps=1000), scaling.uniform_chain(32, 1000)
    with scaling.ReferenceWorker() as worker:
        first, second = worker.measure(big), worker.measure(small)
        # 100 001 bodies take ~20 MB of state and forces beyond the interpreter's ~160 MB
        # (161 MB against 180 MB in benchmarks/scale.py); 5 MB is well within that step.
        assert second.peak_rss < first.peak_rss - 5e6
        assert second.peak_rss >= second.base_rss > 0
        with pytest.raises(EngineError, match=r"reference measurement of uniform_steel_"
                                              r"solitary_32 failed: KeyError: 'leapfrog'"):
            worker.measure(small, integrator="leapfrog")
        assert worker.measure(small).steps == 1000


@pytest.mark.slow
def test_a_worker_that_compiled_the_kernel_does_not_measure(tmp_path, monkeypatch):
    """In a fresh clone numba's cache is empty: the worker that compiles the kernel keeps the
    compiler's memory (50-80 MB), so a second process, loading it from the cache, measures,
    and the run's memory before it is that of a process that found the cache full."""
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))  # the workers' cache: empty
    small = scaling.uniform_chain(32, 1000)
    with scaling.ReferenceWorker() as worker:
        after_compiling = worker.measure(small)
    with scaling.ReferenceWorker() as worker:  # the cache full now
        from_cache = worker.measure(small)
    # 20 MB: two processes that loaded the same modules and kernel differ by a few MB; one
    # holding the compiler is 50-80 MB above (52 MB here; 238 MB against 161 MB in a pipeline)
    assert abs(after_compiling.base_rss - from_cache.base_rss) < 20e6
    assert after_compiling.steps == from_cache.steps == 1000


@pytest.mark.slow
def test_a_damped_scene_is_measured_on_its_own_kernel_version_loaded_before_the_clock(
        tmp_path, monkeypatch):
    """The worker loads the scene's version of the kernel (damped here) before the timed
    set-up, and hands the run on if it had to compile it: the set-up is building the model
    and allocating, not numba's compile (~4 s here, which it was when the worker loaded the
    undamped version whatever the scene)."""
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))  # the workers' cache: empty
    from analysis.runner import load_scene
    damped = load_scene(paths.scene_file("single_container_solitary_damped"), duration=1e-4)
    with scaling.ReferenceWorker() as worker:
        cost = worker.measure(damped)
    # 0.5 s: a 12-body model's set-up takes ~1 ms; loading the kernel from the cache ~0.3 s,
    # compiling it ~4 s
    assert cost.setup_s < 0.5 and cost.steps == 2000
