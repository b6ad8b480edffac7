"""The batched reference kernel against the single-chain kernel on the paper's solitary scenes:
its per-chain wall peak, impulse, arrival time and soft energy are those measured on the
single-chain kernel's trajectory of the same scene."""

import numpy as np
import pytest

from analysis import paths
from analysis.engines import batch, reference
from analysis.measure import batch_outcomes, metrics, observables
from analysis.model import chain
from analysis.setup import scenes

SCENES = ["single_container_solitary", "double_container_solitary", "alternating_solitary"]


def model_of(name, **run):
    scene = scenes.load(paths.scene_file(name))
    return chain.build(scene.with_run(**run) if run else scene)


@pytest.fixture(scope="module")
def batched():
    return batch_outcomes.outcomes([model_of(name) for name in SCENES])


@pytest.fixture(scope="module")
def every_step():
    """The single-chain kernel's trajectory of each scene, sampled at every step."""
    out = {}
    for name in SCENES:
        model = model_of(name)
        model = model_of(name, output_interval=model.scene.run.timestep)
        out[name] = model, reference.simulate(model)
    return out


@pytest.mark.parametrize("i", range(len(SCENES)))
def test_wall_peak_is_the_single_chain_kernels_to_the_bit(batched, every_step, i):
    model, traj = every_step[SCENES[i]]
    peak, when = observables.step_wall_peak(traj)
    # exact: the same arithmetic in the same order (reference's hertz_force, its net force, fused kicks)
    assert batched.wall_peak_N[i] == peak
    assert batched.wall_peak_time_s[i] == when
    normal = reference.simulate(model_of(SCENES[i]), keep_trajectory=False)
    assert observables.step_wall_peak(normal)[0] == peak  # the output interval does not matter


@pytest.mark.parametrize("i", range(len(SCENES)))
def test_impulse_is_the_trapezoid_over_every_step(batched, every_step, i):
    _, traj = every_step[SCENES[i]]
    expected = metrics.impulse(traj.time_s, traj.wall_force_N)
    # 1e-9: the same trapezoid on the same step values, summed in another order (sequential
    # against numpy's pairwise, and dt factored out against diff(t)) over 4e4 steps
    assert batched.impulse_N_s[i] == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize("i", range(len(SCENES)))
def test_arrival_is_the_first_crossing_of_the_level(batched, every_step, i):
    _, traj = every_step[SCENES[i]]
    x = metrics.dynamic(traj.wall_force_N)
    expected = metrics._crossing(traj.time_s, x, batched.arrival_level_N)
    assert np.isfinite(expected)
    # 1e-14: the same interpolation on the same values; the times may differ by an ulp
    assert batched.arrival_time_s[i] == pytest.approx(expected, rel=1e-14)


@pytest.mark.parametrize("i", range(len(SCENES)))
def test_soft_energy_at_the_end_is_the_section_energies_of_the_last_sample(batched, every_step, i):
    model, traj = every_step[SCENES[i]]
    end = batched.run.end[i]
    assert np.array_equal(end.position_m[-1], traj.position_m[-1])  # the same state, bit for bit
    assert np.array_equal(end.contact_force_N[-1], traj.contact_force_N[-1])
    expected = observables.soft_energy(model, traj)[-1]
    table = observables.signals(model, traj.rows(slice(-1, None)))
    columns = [f"energy_{s.label}_J" for s in model.sections if s.material == "ptfe"]
    assert expected == pytest.approx(table[columns].sum(axis=1).iloc[0], rel=1e-15)  # sum order
    assert batched.soft_energy_J[i] == expected  # exact: the same state through the same function
    assert 0.0 < expected < model.striker_energy()


def test_a_stop_time_ends_every_chain_there():
    models = [model_of(name) for name in SCENES]
    run = batch.simulate(models, stop_time_s=1e-3)
    assert run.end_time_s == pytest.approx(1e-3, rel=1e-12)  # whole steps of 50 ns
    for i, name in enumerate(SCENES):
        traj = reference.simulate(model_of(name, duration=1e-3))
        assert run.wall_peak_N[i] == observables.step_wall_peak(traj)[0]  # exact, as above
        assert np.array_equal(run.end[i].position_m[-1], traj.position_m[-1])


def test_chains_with_and_without_gravity_share_a_batch_and_threads_change_nothing():
    models = [model_of("single_container_solitary_no_gravity"), model_of("single_container_solitary")]
    one, two = batch.simulate(models, threads=1), batch.simulate(models, threads=2)
    for i, model in enumerate(models):
        traj = reference.simulate(model, keep_trajectory=False)
        assert one.wall_peak_N[i] == observables.step_wall_peak(traj)[0]  # exact: zero adds nothing
    assert np.array_equal(one.wall_peak_N, two.wall_peak_N)
    assert np.array_equal(one.impulse_N_s, two.impulse_N_s)


def test_chains_of_different_lengths_or_timesteps_are_refused_with_the_reason(make_model):
    short, longer = make_model(), make_model(chain=[{"material": "steel316", "count": 4}])
    with pytest.raises(ValueError, match="chain 1 .* n_bodies: 5 != 4"):
        batch.simulate([short, longer])
    other_dt = make_model(run={"duration": 1.0e-4, "timestep": 2.0e-8, "output_interval": 1.0e-6})
    with pytest.raises(ValueError, match="timestep"):
        batch.simulate([short, other_dt])
    with pytest.raises(ValueError, match="at least one"):
        batch.simulate([])


def test_chains_over_several_blocks_are_each_the_single_chain_kernels_to_the_bit():
    # 11 chains: full blocks of batch.LANES (4) and a part-filled one (padded with copies of
    # the last chain, dropped): random orders of the double container's beads, 1 ms
    from dataclasses import replace
    base = scenes.load(paths.scene_file("double_container_solitary")).with_run(duration=1e-3)
    kinds = {s.material.name: s for s in base.chain}
    rng = np.random.default_rng(4)
    models = []
    for i in range(11):
        order = rng.permutation(["steel316"] * 22 + ["ptfe"] * 10)
        cuts = [0] + [j for j in range(1, 32) if order[j] != order[j - 1]] + [32]
        runs = tuple(replace(kinds[order[a]], count=b - a) for a, b in zip(cuts[:-1], cuts[1:], strict=True))
        models.append(chain.build(replace(base, name=f"random_{i}", chain=runs)))
    assert len(models) > batch.LANES and len(models) % batch.LANES
    run = batch.simulate(models, threads=1)
    for i, model in enumerate(models):
        traj = reference.simulate(model)
        # exact: per chain the same arithmetic in the same order, whatever its lane and block
        assert run.wall_peak_N[i] == observables.step_wall_peak(traj)[0]
        assert np.array_equal(run.end[i].position_m[-1], traj.position_m[-1])
        assert np.array_equal(run.end[i].velocity_m_s[-1], traj.velocity_m_s[-1])
        assert np.array_equal(run.end[i].contact_force_N[-1], traj.contact_force_N[-1])
