"""Tier 3: the LAMMPS engine: rendered inputs, analytic collisions, rest, cross-code check."""

import os
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from analysis import paths
from analysis.engines import reference
from analysis.engines.lammps import dumps, render, run
from analysis.errors import EngineError
from analysis.measure import observables
from analysis.model import chain, hertz
from analysis.paths import REPO
from analysis.runner import run_engine
from analysis.setup import scenes
from tests.helpers import analytic, two_sphere_collision

GOLDEN = Path(__file__).parent / "golden"
GOLDEN_SCENES = ["double_container_precompressed_solitary", "uniform_steel_shock",
                 "single_container_solitary_damped"]


def _render(model, tmp_path):
    render.render(model, tmp_path)
    return (tmp_path / paths.LAMMPS_INPUT).read_text(), (tmp_path / paths.LAMMPS_DATA).read_text()


@pytest.mark.parametrize("name", GOLDEN_SCENES)
def test_rendered_input_matches_golden_file(name, tmp_path):
    """Pins the rendered text; after an intended change, regenerate with
    UPDATE_GOLDEN=1 pytest tests/test_lammps.py and review the diff."""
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


@pytest.mark.lammps
@pytest.mark.parametrize("mat1,mat2", [("steel316", "steel316"), ("steel316", "ptfe")])
def test_lammps_two_bead_collision_against_analytic(make_model, tmp_path, mat1, mat2):
    """Peak overlap and force of a sphere-sphere collision in LAMMPS against Hertz, with
    E* computed independently from E and nu: a wrongly mixed cross modulus fails."""
    delta_a, force_a, t_c_a = analytic(mat1, mat2)
    dt = t_c_a / 5000  # 5000 steps per contact: the peak is resolved to ~1e-7
    model = two_sphere_collision(make_model, mat1, mat2, timestep=dt, duration=round(0.6 * t_c_a / dt) * dt,
                                 output_interval=dt)
    traj = run_engine(model, "lammps", tmp_path)
    overlap = model.radius[0] + model.radius[1] - (traj.position_m[:, 0] - traj.position_m[:, 1])
    # 1e-5: sampling every step puts a sample within dt/2 of the peak (error ~(dt/t_c)^2 ~ 1e-7);
    # the rest is the integration error. A mis-mixed modulus is off by percent.
    assert traj.contact_force_N[:, 0].max() == pytest.approx(force_a, rel=1e-5)
    assert overlap.max() == pytest.approx(delta_a, rel=1e-5)


@pytest.mark.lammps
def test_lammps_bead_on_wall_stays_at_rest(make_model, tmp_path):
    model = make_model(chain=[{"material": "steel316", "count": 1}],
                       striker={"material": "al2o3", "mass": 0.47e-3, "velocity": 0.0},
                       wall={"material": "steel316"}, gravity=9.81,
                       run={"duration": 1.0e-3, "timestep": 1.0e-8, "output_interval": 1.0e-5})
    traj = run_engine(model, "lammps", tmp_path)
    # Same bound as the reference test: 1e-9 m/s over 1 ms.
    assert np.abs(traj.velocity_m_s).max() < 1e-9
    # The wall carries the weight of bead and striker, to round-off.
    np.testing.assert_allclose(traj.wall_force_N, 9.81 * model.mass.sum(), rtol=1e-9)


@pytest.mark.lammps
def test_lammps_agrees_with_reference_on_a_small_chain(make_model, tmp_path):
    """7 beads, steel and PTFE, wall, gravity and an added force, same dt: both codes are
    velocity Verlet on the same model, so they differ only by floating-point round-off."""
    model = make_model(chain=[{"material": "steel316", "count": 3},
                              {"material": "ptfe", "count": 2},
                              {"material": "steel316", "count": 2}],
                       wall={"material": "steel316"}, gravity=9.81,
                       added_force={"beads": [1], "force": 2.38},
                       sensors={"top": 2, "soft": 4, "bottom": 7},
                       run={"duration": 3.0e-4, "timestep": 1.0e-8, "output_interval": 1.0e-6})
    ref = reference.simulate(model)
    lmp = run_engine(model, "lammps", tmp_path)
    assert lmp.wall_force_N.max() > 2.38 + 1.0  # the pulse has reached the wall
    scale = ref.contact_force_N.max()
    # 1e-8 of the largest force: round-off (1e-16 per operation) amplified by the chain's
    # sensitivity over 3e4 steps; measured ~1e-10. A wrong stiffness or a missing effect
    # shows at 1e-3 or more.
    np.testing.assert_allclose(lmp.contact_force_N, ref.contact_force_N, rtol=0, atol=1e-8 * scale)
    np.testing.assert_allclose(lmp.wall_force_N, ref.wall_force_N, rtol=0, atol=1e-8 * scale)
    np.testing.assert_allclose(lmp.velocity_m_s, ref.velocity_m_s, rtol=0,
                               atol=1e-8 * np.abs(ref.velocity_m_s).max())


WALL_SCENE = dict(chain=[{"material": "steel316", "count": 3}, {"material": "ptfe", "count": 2},
                         {"material": "steel316", "count": 2}],
                  wall={"material": "steel316"}, gravity=9.81,
                  added_force={"beads": [1], "force": 2.38},
                  sensors={"top": 2, "soft": 4, "bottom": 7},
                  # Samples 1000 steps apart: the sampled peak misses the true one.
                  run={"duration": 3.0e-4, "timestep": 1.0e-8, "output_interval": 1.0e-5})


@pytest.mark.lammps
def test_lammps_wall_force_max_over_every_step_agrees_with_reference(make_model, tmp_path):
    """LAMMPS tracks the largest wall force over every step inside its run (fix vector in
    templates/effects/wall.lmp.j2), as the reference does in its loop."""
    model = make_model(**WALL_SCENE)
    ref = reference.simulate(model)
    lmp = run_engine(model, "lammps", tmp_path)
    assert lmp.wall_force_max_N > 2.38 + 1.0  # the pulse has reached the wall
    # 1e-9: the two codes' wall forces differ by round-off (measured ~1e-11 relative here).
    assert lmp.wall_force_max_N == pytest.approx(ref.wall_force_max_N, rel=1e-9)
    # Exact step, unless round-off breaks a tie of two steps within 1e-9 of each other at
    # the peak (the force changes by ~(dt/t_c)^2 ~ 1e-6 relative between steps there).
    assert abs(lmp.wall_force_max_time_s - ref.wall_force_max_time_s) <= lmp.timestep_s * 1.5
    assert lmp.wall_force_max_N >= lmp.wall_force_N.max()
    assert lmp.wall_force_max_N > lmp.wall_force_N.max() * (1 + 1e-9)  # samples miss the peak


@pytest.mark.lammps
def test_lammps_log_shows_energy_conserved(make_model, tmp_path):
    """log.lammps' thermo (templates/chain.lmp.j2) gives the kinetic, elastic and body-force
    energies and their sum: the sum stays constant, and each term is what the signals
    compute from the same run's dumped state."""
    model = make_model(**{**WALL_SCENE, "run": {"duration": 3.0e-4, "timestep": 1.0e-8,
                                                 "output_interval": 1.0e-6}})
    lmp = run_engine(model, "lammps", tmp_path, keep_dumps=True)
    table = dumps.thermo(tmp_path / paths.LAMMPS_LOG)
    assert list(table.columns) == ["step", "time", "c_kinetic", "v_elastic", "v_potential",
                                   "v_total", "v_largest_contact"]
    assert len(table) == render.THERMO_LINES + 1  # steps 0, 1 %, ..., 100 % of the run
    signals = observables.signals(model, lmp).set_index(lmp.time_s.round(12))
    at = signals.loc[(table["step"] * model.scene.run.timestep).round(12)]
    energy = observables.summary(model, lmp, signals.reset_index(drop=True))["striker_energy_J"]
    # 1e-10 of the striker's energy: thermo prints 12 digits of energies up to ~10x it
    # (the static elastic energy); the formulas are the same 2/5 k delta^(5/2) and 1/2 m v^2.
    for thermo_column, signal in (("c_kinetic", "energy_kinetic_J"),
                                  ("v_elastic", "energy_elastic_J"),
                                  ("v_potential", "energy_potential_J")):
        np.testing.assert_allclose(table[thermo_column], at[signal], rtol=0, atol=1e-10 * energy)
    # 1e-6 of the striker's energy: velocity Verlet's energy error at 100 steps per contact
    # time is ~1e-7 of it; a missing term (the wall's, the magnet's) would be ~1e-2.
    assert np.ptp(table["v_total"]) < 1e-6 * energy
    rows = np.searchsorted(lmp.time_s, at.index.to_numpy())
    # 1e-11: the same LAMMPS forces, printed to 12 digits
    np.testing.assert_allclose(table["v_largest_contact"], lmp.contact_force_N[rows].max(axis=1),
                               rtol=1e-11)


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
    assert long["total"] == "c_kinetic+v_potential" and long["every"] == 1000


@pytest.mark.lammps
def test_lammps_split_types_and_no_wall_agree_with_reference(make_model, tmp_path):
    """A model whose steel-steel contacts need two moduli (types split) runs in LAMMPS as in
    the reference; with no wall both engines give a wall maximum of 0 at t = 0."""
    model = _stiffened(make_model(chain=[{"material": "steel316", "count": 6}],
                                  run={"duration": 1.0e-4, "timestep": 1.0e-8,
                                       "output_interval": 1.0e-6}), contact=3)
    ref = reference.simulate(model)
    lmp = run_engine(model, "lammps", tmp_path)
    scale = ref.contact_force_N.max()
    assert lmp.contact_force_N[:, 3].max() > 0.1 * scale  # the stiffened contact was loaded
    # 1e-8 of the largest force: round-off only, as in the small-chain test; one contact
    # with the other type pair's modulus would be off by ~20 % of its force.
    np.testing.assert_allclose(lmp.contact_force_N, ref.contact_force_N, rtol=0, atol=1e-8 * scale)
    assert (lmp.wall_force_max_N, lmp.wall_force_max_time_s) == (0.0, 0.0)
    assert (ref.wall_force_max_N, ref.wall_force_max_time_s) == (0.0, 0.0)


@pytest.mark.lammps
def test_lammps_on_two_ranks_agrees_with_one(make_model, tmp_path):
    """mpiexec -n 2: the chain split between two ranks gives the same run to round-off."""
    model = make_model(**WALL_SCENE)
    render.render(model, tmp_path)
    run.run(tmp_path, ranks=2)
    two = dumps.parse(model, tmp_path)
    assert "on 2 procs" in (tmp_path / paths.LAMMPS_LOG).read_text()
    ref = reference.simulate(model)
    scale = ref.contact_force_N.max()
    # 1e-8 of the largest force: the same round-off bound as one rank (the order of the
    # force sums may change across ranks).
    np.testing.assert_allclose(two.contact_force_N, ref.contact_force_N, rtol=0, atol=1e-8 * scale)
    # 1e-9: as in the one-rank test of the running maximum.
    assert two.wall_force_max_N == pytest.approx(ref.wall_force_max_N, rel=1e-9)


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


@pytest.mark.lammps
def test_lammps_error_is_surfaced(make_model, tmp_path, monkeypatch):
    model = make_model()
    real_render = render.render

    def broken_render(model, workdir):
        path = real_render(model, workdir)
        path.write_text(path.read_text().replace("fix             integrate all nve",
                                                 "fix             integrate all nve/bogus"))
        return path

    monkeypatch.setattr(render, "render", broken_render)
    with pytest.raises(EngineError, match=r"ERROR: .*nve/bogus"):
        run_engine(model, "lammps", tmp_path)


def test_missing_lmp_is_a_clear_error(monkeypatch, tmp_path):
    monkeypatch.setattr(run.sys, "executable", str(tmp_path / "python"))
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(EngineError, match="lmp' not found"):
        run.executable()

