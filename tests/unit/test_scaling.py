"""Cost and scale: the uniform chains of benchmarks/scale.py and LAMMPS' log parsers (the
measurements, in processes of their own, against the cost estimates that refuse runs:
tests/integration/test_scaling.py)."""

import subprocess
import sys

import pytest

from analysis import paths
from analysis.engines import scaling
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


@pytest.mark.parametrize("option", [["--sizes", "32", "0"], ["--repeats", "two"]])
def test_the_cost_benchmark_refuses_a_bad_count_in_one_line(option):
    done = subprocess.run([sys.executable, str(paths.REPO / "benchmarks/scale.py"), *option],
                          capture_output=True, text=True, cwd=paths.REPO)
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr.splitlines()[-1] == (
        f"scale.py: error: argument {option[0]}: {option[-1]!r} is not a whole number of at "
        "least 1")
