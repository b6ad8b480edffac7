"""The LAMMPS engine run: analytic collisions, rest, the cross-code check, two ranks, errors
(its rendered inputs, without lmp, are in tests/unit/test_lammps.py)."""

import numpy as np
import pytest

from analysis import paths
from analysis.engines import reference
from analysis.engines.lammps import dumps, render, run
from analysis.errors import EngineError
from analysis.measure import observables
from analysis.model import chain
from analysis.runner import run_engine
from tests.helpers import analytic, two_sphere_collision
from tests.unit.test_lammps import _stiffened

WALL_SCENE = dict(chain=[{"material": "steel316", "count": 3}, {"material": "ptfe", "count": 2},
                         {"material": "steel316", "count": 2}],
                  wall={"material": "steel316"}, gravity=9.81,
                  added_force={"beads": [1], "force": 2.38},
                  sensors={"top": 2, "soft": 4, "bottom": 7},
                  # Samples 1000 steps apart: the sampled peak misses the true one.
                  run={"duration": 3.0e-4, "timestep": 1.0e-8, "output_interval": 1.0e-5})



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


@pytest.mark.lammps
def test_lammps_wall_force_max_over_every_step_agrees_with_reference(make_model, tmp_path):
    """LAMMPS tracks the largest wall force over every step inside its run (fix ave/histo in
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
def test_lammps_wall_force_max_is_the_largest_of_every_step(make_model, tmp_path):
    """The running maximum in the log (fix ave/histo, and its step from fix vector's history)
    is the largest wall force of a dump of every step, and its step the first that reaches it:
    exactly, since both print the same LAMMPS doubles at 17 digits."""
    dt = 1.0e-7  # ~150 steps per contact time: coarse, but only the bookkeeping is tested
    model = make_model(**{**WALL_SCENE, "run": {"duration": 3.0e-4, "timestep": dt,
                                                 "output_interval": dt}})
    lmp = run_engine(model, "lammps", tmp_path)
    assert lmp.wall_force_N.max() > 2.38 + 1.0  # the pulse has reached the wall
    assert lmp.wall_force_max_N == lmp.wall_force_N.max()
    assert lmp.wall_force_max_time_s == lmp.time_s[np.argmax(lmp.wall_force_N)]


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
    assert len(table) == render.ENERGY_LINES + 1  # steps 0, 10 %, ..., 100 % of the run
    progress = (tmp_path / paths.LAMMPS_PROGRESS).read_text()  # what the progress bar follows
    assert run.last_step(progress) == model.scene.run.steps
    assert len(progress.splitlines()) == 1 + render.PROGRESS_LINES + 1  # title, 0, 1 %, ..., 100 %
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


@pytest.mark.lammps
def test_lammps_error_is_surfaced(make_model, tmp_path, monkeypatch):
    model = make_model()
    real_render = render.render

    def broken_render(model, workdir, **options):
        path = real_render(model, workdir, **options)
        path.write_text(path.read_text().replace("fix             integrate all nve",
                                                 "fix             integrate all nve/bogus"))
        return path

    monkeypatch.setattr(render, "render", broken_render)
    with pytest.raises(EngineError, match=r"ERROR: .*nve/bogus"):
        run_engine(model, "lammps", tmp_path)


@pytest.mark.lammps
def test_a_slim_run_writes_the_full_runs_numbers_of_its_series(tmp_path):
    """The ensembles' slim run (the double container's wall, striker contact and soft
    sections, analysis.studies.ensembles.study.series) against the full run of the same
    realisation: its series are the full dumps' bit for bit (exact: the same LAMMPS run, its
    doubles printed at %.17g in both, which round-trips them; only what is printed differs),
    the rest NaN, the wall's maximum over every step the same; and the ensemble's measures
    of it are those of the full run."""
    from analysis.model.realisations import draw
    from analysis.runner import load_scene
    from analysis.setup.schema import load_validated
    from analysis.studies.ensembles import study
    config = load_validated(paths.ENSEMBLE_STUDY, "ensembles.schema.json")
    scene = load_scene(paths.scene_file("double_container_shock"), duration=1e-3)
    model = draw(scene, 1, config)
    series = study.series(model)
    full = run_engine(model, "lammps", tmp_path / "full")
    slim = run_engine(model, "lammps", tmp_path / "slim", series=series)
    kept = series.keep(full)
    for name in ("time_s", "position_m", "velocity_m_s", "contact_force_N", "wall_force_N"):
        np.testing.assert_array_equal(getattr(slim, name), getattr(kept, name), err_msg=name)
    assert np.isnan(slim.position_m[:, 3]).all()  # bead 3, top steel: not written
    assert (slim.wall_force_max_N, slim.wall_force_max_time_s) == (
        full.wall_force_max_N, full.wall_force_max_time_s)
    assert slim.wall_force_N.max() > 0  # the pulse has reached the wall within the 1 ms
    np.testing.assert_equal(study.measures({scene.name: model}, {scene.name: slim}, [], "lammps"),
                            study.measures({scene.name: model}, {scene.name: full}, [], "lammps"))


@pytest.mark.lammps
def test_a_slim_run_of_every_body_is_the_full_run(tmp_path):
    """Series.whole (the accuracy study's LAMMPS runs): every series written slim and read
    without MDAnalysis is the full dumps' read with MDAnalysis, bit for bit (the same run,
    doubles at %.17g in both), none NaN."""
    from analysis.engines.lammps import Series
    from analysis.runner import load_scene
    model = chain.build(load_scene(paths.scene_file("double_container_solitary"), duration=5e-4))
    full = run_engine(model, "lammps", tmp_path / "full")
    slim = run_engine(model, "lammps", tmp_path / "slim", series=Series.whole(model.n_bodies))
    for name in ("time_s", "position_m", "velocity_m_s", "contact_force_N", "wall_force_N",
                 "wall_force_max_N", "wall_force_max_time_s"):
        np.testing.assert_array_equal(getattr(slim, name), getattr(full, name), err_msg=name)
    assert not np.isnan(slim.position_m).any()
