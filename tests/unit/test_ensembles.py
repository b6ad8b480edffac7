"""Ensembles of the chaotic scenes (analysis.studies.ensembles.study): reproducible draws of the
stated size, the scenes and claims they cover, and claims decided on the fraction of
realisations in which they hold."""

import numpy as np
import pytest

from analysis import paths
from analysis.engines.lammps import Series
from analysis.errors import EngineError, InputError
from analysis.measure import statistics
from analysis.model import chain, realisations
from analysis.paper import claims
from analysis.setup import scenes
from analysis.setup.schema import load_validated
from analysis.studies.ensembles import study as ensembles

CONFIG = load_validated(paths.ENSEMBLE_STUDY, "ensembles.schema.json")
PAPER = {p.stem for p in paths.SCENES.glob("*.yaml")}


def test_the_scenes_are_the_chaotic_ones_and_the_partners_of_their_claims():
    names, used = ensembles.ensemble_scenes({"double_container_shock"}, PAPER)
    assert {c.key for c in used} == {"shock_transformer", "shock_rise", "alternating_worse"}
    assert names == sorted({"double_container_shock", "double_container_solitary",
                            "uniform_steel_shock", "alternating_shock"})
    # a claim whose partner scene was not run is left out, not half evaluated
    names, used = ensembles.ensemble_scenes({"double_container_shock"},
                                            PAPER - {"uniform_steel_shock"})
    assert "shock_rise" not in {c.key for c in used}


def test_draws_are_reproducible_of_the_stated_size_and_none_without_spread():
    scene = scenes.load(paths.scene_file("double_container_shock"))
    nominal = chain.build(scene)
    a, b = realisations.draw(scene, 3, CONFIG), realisations.draw(scene, 3, CONFIG)
    np.testing.assert_array_equal(a.mass, b.mass)  # same seed, realisation and scene
    assert a.velocity[0] == b.velocity[0]
    other = realisations.draw(scene, 4, CONFIG)
    assert other.velocity[0] != a.velocity[0]
    # 64 draws of the speed: their relative spread is the configured one; 4 standard
    # errors (sd / sqrt(2 n)) of slack for the sample's own scatter
    speeds = np.array([realisations.draw(scene, i, CONFIG).velocity[0] for i in range(64)])
    spread = np.std(speeds / nominal.velocity[0] - 1.0)
    assert spread == pytest.approx(CONFIG["striker_speed_spread"], rel=4 / np.sqrt(128))
    # PTFE beads vary more than steel ones, as configured (every bead drawn on its own)
    ratio = a.mass[1:] / nominal.mass[1:] - 1.0
    soft = np.array([m == "ptfe" for m in a.material[1:]])
    assert np.std(ratio[soft]) > 3 * np.std(ratio[~soft]) > 0
    still = realisations.draw(scene, 3, {**CONFIG, "striker_speed_spread": 0.0,
                                      "bead_mass_spread": {}})
    np.testing.assert_array_equal(still.mass, nominal.mass)  # exact: factors of 1.0
    np.testing.assert_array_equal(still.position, nominal.position)
    assert still.velocity[0] == nominal.velocity[0]


def test_a_claim_is_decided_on_the_fraction_of_realisations_where_it_holds():
    claim = next(c for c in claims.CLAIMS if c.key == "alternating_worse")  # a > b
    holds, fails = (20.0, 10.0), (10.0, 20.0)
    for samples, verdict in (([holds] * 9 + [fails], "agrees"),        # 90 % >= 80 %
                             ([holds] * 5 + [fails] * 5, "undecided"),  # 50 %
                             ([holds] + [fails] * 9, "does not agree")):  # 10 % <= 20 %
        summary = ensembles.claim_summary(claim, samples, CONFIG)
        assert summary["verdict"] == verdict and summary["realisations"] == 10
    summary = ensembles.claim_summary(claim, [holds] * 9 + [fails], CONFIG)
    assert summary["holds_fraction"] == pytest.approx(0.9)
    assert summary["quantiles"][0][1] == 20.0  # the median of the first number


def test_two_sample_tests_tell_one_distribution_from_two():
    rng = np.random.default_rng(1)
    same = statistics.two_sample(rng.normal(0, 1, 8), rng.normal(0, 1, 64))
    apart = statistics.two_sample(rng.normal(5, 1, 8), rng.normal(0, 1, 64))
    # 0.01: five standard deviations apart, 8 against 64 samples, the p-values are ~1e-6
    assert apart["mann_whitney_p"] < 0.01 and apart["kolmogorov_smirnov_p"] < 0.01
    assert same["mann_whitney_p"] > 0.01 and same["n"] == [8, 64]


def test_a_bad_ensembles_file_is_one_line_naming_the_key(tmp_path):
    bad = tmp_path / "ensembles.yaml"
    bad.write_text(paths.ENSEMBLE_STUDY.read_text() + "realisation: 12\n")
    with pytest.raises(InputError) as raised:
        load_validated(bad, "ensembles.schema.json")
    assert str(bad) in str(raised.value) and "realisation" in str(raised.value)
    assert "\n" not in str(raised.value)


def test_ensembles_past_the_time_limit_are_refused_before_any_run(tmp_path):
    loaded = {n: scenes.load(paths.scene_file(n)) for n in PAPER}
    names, _ = ensembles.ensemble_scenes({"double_container_shock"}, PAPER)
    ensembles.check_cost(loaded, names, CONFIG, paths.ENSEMBLE_STUDY)  # the default runs
    huge = {**CONFIG, "realisations": 10**8}
    with pytest.raises(InputError) as raised:
        ensembles.check_cost(loaded, names, huge, paths.ENSEMBLE_STUDY)
    assert "realisations" in str(raised.value) and "over the limit" in str(raised.value)


def _short_runs(names, duration=2e-4):
    """Realisation 0 of the scenes, cut to duration (s), in the reference: models, trajectories."""
    from analysis.engines import reference
    models = {n: realisations.draw(scenes.load(paths.scene_file(n)).with_run(duration=duration),
                                   0, CONFIG) for n in names}
    return models, {n: reference.simulate(m) for n, m in models.items()}


def test_the_slim_lammps_series_hold_everything_the_ensemble_reads(monkeypatch):
    """check_series: every scene measure and claim value is the same (bit for bit, NaN for
    NaN) from the series a slim LAMMPS run writes alone; a series left out is one line."""
    names = ["double_container_shock", "double_container_solitary", "uniform_steel_shock"]
    used = [c for c in claims.CLAIMS if c.key in ("shock_transformer", "shock_rise")]
    models, trajectories = _short_runs(names)
    full = ensembles.measures(models, trajectories, used, "reference")
    ensembles.check_series(models, trajectories, used, "reference", full)
    # the double container: the striker and bead 1, each soft section with a bead either
    # side, the bottom bead (the wall force): 17 of 33 bodies
    assert ensembles.series(models["double_container_shock"]).bodies == (
        0, 1, *range(8, 15), *range(19, 26), 32)
    # without the bead below each soft section (its boundary contact's overlap), their
    # energy is NaN: refused, naming the scenes
    original = ensembles.series

    def without_below(model):
        below = {s.last_bead + 1 for s in model.sections if s.material == ensembles.SOFT}
        return Series(tuple(set(original(model).bodies) - below), model.n_bodies)

    monkeypatch.setattr(ensembles, "series", without_below)
    with pytest.raises(EngineError, match="scene measures of double_container_shock, "
                                          "double_container_solitary read series") as raised:
        ensembles.check_series(models, trajectories, used, "reference", full)
    assert "\n" not in str(raised.value)
