"""Cost and scale: the uniform chains of benchmarks/scale.py, the measurements, and the cost
estimates that refuse runs (analysis.engines.cost) against what a run really takes."""

import pytest

from analysis.engines import cost, scaling
from analysis.engines.lammps import render
from analysis.errors import InputError
from analysis.model import chain


def test_uniform_chain_has_the_asked_length_and_run():
    scene = scaling.uniform_chain(1000, steps=200, output_every=50)
    assert scene.bead_count == 1000 and scene.name == "uniform_steel_solitary_1000"
    assert (scene.run.steps, scene.run.steps_per_output) == (200, 50)
    assert scene.wall is not None and scene.gravity is not None  # the paper chain's effects
    short = scaling.uniform_chain(10, steps=100)
    assert short.sensors == {"top": 4}  # the middle (16) and bottom (29) sensors are dropped
    assert short.run.steps_per_output == 100  # no output_every: first and last step only
    with pytest.raises(InputError, match="multiple"):
        scaling.uniform_chain(10, steps=100, output_every=30)


def test_long_chain_has_three_atom_types():
    """10 000 beads: still striker + steel types and two pair_coeff lines (was 10 001 types,
    i.e. 5e7 type pairs)."""
    ctx = render.context(chain.build(scaling.uniform_chain(10_000, steps=100)))
    assert len(ctx["types"]) == 2 and len(ctx["type_pairs"]) == 2


def test_log_parsers_read_lammps_breakdown():
    log = """Per MPI rank memory allocation (min/avg/max) = 5.2 | 5.2 | 5.25 Mbytes
Loop time of 0.5 on 1 procs for 100 steps with 33 atoms
Section |  min time  |  avg time  |  max time  |%varavg| %total
Pair    | 0.25513    | 0.25       | 0.25513    |   0.0 | 50.00
Output  | 0.1        | 0.1        | 0.1        |   0.0 | 20.00
Other   |            | 0.03737    |            |       |  4.72
"""
    assert scaling.log_timings(log) == {"Pair": 0.25, "Output": 0.1, "Other": 0.03737}
    assert scaling.log_memory(log) == 5.25 * 2**20


def test_reference_measurement():
    measured = scaling.measure_reference(scaling.uniform_chain(100, steps=10_000))
    assert (measured.engine, measured.n_bodies, measured.steps, measured.outputs) == (
        "reference", 101, 10_000, 2)
    assert measured.loop_s > 0 and measured.peak_rss >= measured.base_rss > 0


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
