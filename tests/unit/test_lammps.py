"""The LAMMPS engine without lmp: rendered inputs against golden files, atom types as contact
laws, effect blocks, the thermo's elastic energy, the command line and its errors (the runs
are in tests/integration/test_lammps.py)."""

import os
from dataclasses import replace
from pathlib import Path

import pytest

from analysis import paths
from analysis.engines.lammps import dumps, last_step, render, run
from analysis.errors import EngineError
from analysis.model import chain, hertz
from analysis.paths import REPO
from analysis.setup import scenes

GOLDEN = Path(__file__).parents[1] / "golden"  # tests/golden/
GOLDEN_SCENES = ["double_container_precompressed_solitary", "uniform_steel_shock",
                 "single_container_solitary_damped"]


def _render(model, tmp_path):
    render.render(model, tmp_path)
    return (tmp_path / paths.LAMMPS_INPUT).read_text(), (tmp_path / paths.LAMMPS_DATA).read_text()


@pytest.mark.parametrize("name", GOLDEN_SCENES)
def test_rendered_input_matches_golden_file(name, tmp_path):
    """Pins the rendered text; after an intended change, regenerate with
    UPDATE_GOLDEN=1 pytest tests/unit/test_lammps.py and review the diff."""
    scene = scenes.load(REPO / f"inputs/scenes/{name}.yaml")
    # The relative path the pipeline passes, so the header is machine-independent.
    scene = replace(scene, path=f"inputs/scenes/{name}.yaml")
    text, data = _render(chain.build(scene), tmp_path)
    for suffix, rendered in (("lmp", text), ("data", data)):
        golden = GOLDEN / f"{name}.{suffix}"
        if os.environ.get("UPDATE_GOLDEN"):
            golden.write_text(rendered)
        assert rendered == golden.read_text()


def _each_contact_gets_its_modulus(model):
    """Every contact's type pair carries the modulus that gives that contact the model's k."""
    types, _, pairs = render.atom_types(model)
    for c, (modulus, r_lammps) in enumerate(render.contact_moduli(model)):
        pair = tuple(sorted((types[c], types[c + 1])))
        assert pairs[pair] == modulus  # exact: the same k and R* give the same E
        # 1e-12: 4/3 (E/2) sqrt(R*) inverts modulus_for up to a few roundings.
        assert hertz.stiffness(modulus / 2, r_lammps) == pytest.approx(
            model.contact_stiffness[c], rel=1e-12)
    return types, pairs


def test_atom_types_are_contact_laws_not_bodies():
    """The double container: striker, steel and PTFE types, four touching type pairs; the
    data file declares 3 types, so LAMMPS' per-type-pair tables stay 3 x 3 at any length."""
    model = chain.build(scenes.load(REPO / "inputs/scenes/double_container_solitary.yaml"))
    types, pairs = _each_contact_gets_its_modulus(model)
    assert types == [1] + [2] * 8 + [3] * 5 + [2] * 6 + [3] * 5 + [2] * 8
    assert sorted(pairs) == [(1, 2), (2, 2), (2, 3), (3, 3)]
    data = render.context(model)
    assert len(data["types"]) == 3 and len(data["type_pairs"]) == 4


def _stiffened(model, contact: int, factor: float = 1.5):
    """The model with one contact's stiffness changed: its type pair now needs two moduli."""
    k = model.contact_stiffness.copy()
    k[contact] *= factor
    return replace(model, contact_stiffness=k)


def test_types_split_when_a_type_pair_would_need_two_moduli(make_model):
    model = _stiffened(make_model(chain=[{"material": "steel316", "count": 6}]), contact=3)
    types, pairs = _each_contact_gets_its_modulus(model)
    assert types == [1, 2, 2, 2, 3, 3, 3]  # bead 4 starts a second type of the steel law
    # striker-steel; steel-steel within each steel type; the stiffened contact between them.
    assert sorted(pairs) == [(1, 2), (2, 2), (2, 3), (3, 3)]


EFFECT_COMMANDS = {"gravity": "fix             gravity all gravity",
                   "added_force": "fix             added_force added_force addforce",
                   "wall": "fix             wall bottom_bead wall/gran"}


@pytest.mark.parametrize("effect", list(EFFECT_COMMANDS))
def test_effect_block_appears_only_when_named(make_model, tmp_path, effect):
    keys = {"wall": {"material": "steel316"}, "gravity": 9.81,
            "added_force": {"beads": [1], "force": 2.38}}
    with_it, _ = _render(make_model(**keys), tmp_path / "with")
    without, _ = _render(make_model(**{**keys, effect: None}), tmp_path / "without")
    assert EFFECT_COMMANDS[effect] in with_it
    assert EFFECT_COMMANDS[effect] not in without
    for other, command in EFFECT_COMMANDS.items():
        if other != effect:
            assert command in without
    if effect == "wall":
        assert "f_wall[4]" not in without


def test_thermo_leaves_the_elastic_energy_out_past_its_contact_limit():
    """Past ELASTIC_MAX_CONTACTS the thermo's formula would cost more than the steps between
    its lines: no v_elastic then, and the total says what it sums."""
    from analysis.engines import scaling
    short = render.thermo_context(chain.build(scaling.uniform_chain(10, steps=1000)))
    assert short["elastic"] and short["total"] == "c_kinetic+v_potential+v_elastic"
    assert short["every"] == render.THERMO_MIN_STEPS  # 1000 steps: not every 10
    long = render.thermo_context(chain.build(
        scaling.uniform_chain(render.ELASTIC_MAX_CONTACTS + 1, steps=100_000)))
    assert long["elastic"] == "" and long["elastic_chunks"] == []
    assert long["total"] == "c_kinetic+v_potential"
    assert long["every"] == 100_000 // render.ENERGY_LINES
    assert long["progress_every"] == 100_000 // render.PROGRESS_LINES


def test_timing_runs_leave_out_the_extras_they_are_not_given(make_model, tmp_path):
    """render.EXTRAS one at a time: the wall's running maximum, the thermo's energy rows
    through the run (else at the first and the last step), the progress file."""
    model = make_model(wall={"material": "steel316"}, run={"duration": 1e-4, "timestep": 1e-8,
                                                          "output_interval": 1e-6})
    steps = model.scene.run.steps
    marks = {"wall_max": "fix             wall_peak ",
             "energy": f"thermo          {steps // render.ENERGY_LINES}\n",
             "progress": f"fix             progress all print {steps // render.PROGRESS_LINES} "}
    for extras in [(), *[(e,) for e in render.EXTRAS], render.EXTRAS]:
        render.render(model, tmp_path, dumps=False, extras=extras)
        text = (tmp_path / paths.LAMMPS_INPUT).read_text()
        for extra, mark in marks.items():
            assert (mark in text) == (extra in extras), (extras, extra)
        assert ("wall_max_print" in text) == ("wall_max" in extras)
        assert (f"thermo          {steps}\n" in text) == ("energy" not in extras)
    with pytest.raises(ValueError, match="unknown LAMMPS extras"):
        render.context(model, extras=("dumps",))


def test_progress_file_gives_its_last_complete_step():
    """run.run follows the progress file while lmp writes it: a title, then a step a line;
    a line still being written is not read."""
    assert last_step("") is None and last_step("# step (of 400)\n") is None
    assert last_step("# step (of 400)\n0\n100\n") == 100
    assert last_step("# step (of 400)\n0\n100\n20") == 100  # '200' half written


def test_missing_wall_maximum_is_a_clear_error(tmp_path):
    log = tmp_path / paths.LAMMPS_LOG
    log.write_text("wall_force_max_N 2.5 at_step 0 step 0\nLoop time of 1.0 on 1 procs\n")
    with pytest.raises(EngineError, match="printed at the last step"):
        dumps.wall_force_max(log, steps=100)  # only the step-0 line: the run did not finish
    log.write_text("wall_force_max_N 2.5 at_step 0 step 0\nwall_force_max_N 4.5 at_step 7 step 100\n")
    assert dumps.wall_force_max(log, steps=100) == (4.5, 7)


def test_mpi_command_line():
    assert run.command(1)[0].endswith("lmp")
    assert run.command(2)[:3] == [run.mpiexec(), "-n", "2"]
    with pytest.raises(EngineError, match="ranks >= 1"):
        run.command(0)


def test_missing_lmp_is_a_clear_error(monkeypatch, tmp_path):
    monkeypatch.setattr(run.sys, "executable", str(tmp_path / "python"))
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(EngineError, match="lmp' not found"):
        run.executable()
