"""The report's prose says what its numbers say: the claims' verdicts over a range of values,
the design section from a small made-up record, and the disagreement studies' conclusions and
tables from small made-up results, rendered as the report renders them. Each text is checked
for an unfilled placeholder, a percentage on the other side of its verdict's band edge, and
(a band verdict) the paper value it is against."""

import json
import re
from decimal import Decimal

import numpy as np
import pytest
import yaml

from analysis import paths
from analysis.paper import claims
from analysis.studies import disagreements
from analysis.studies.design import report as design_report
from analysis.studies.design import results as design_results
from analysis.studies.design.space import scene_name
from analysis.studies.disagreements import alternating, common, gravity, precompression, steel_speed
from analysis.studies.disagreements import report as disagreements_report
from analysis.templating import render

# The report's own capitals; any other all-capitals word in running text is a constant's
# name left where its value should be (DEPARTURE, AGREE_REL).
ACRONYMS = {"LAMMPS", "PTFE"}
NEAR = re.compile(r"\b(agrees|close|differs) \(([\d.]+) % (above|below) the paper's (\w+) ")


def unfilled(text: str) -> list[str]:
    """What in text is a placeholder, a template's markup or a missing number."""
    found = re.findall(r"\{\{|\}\}|\{%|%\}", text)
    found += [w for w in re.findall(r"\b[A-Z][A-Z0-9_]{3,}\b", text) if w not in ACRONYMS]
    return found + re.findall(r"\b(?:None|nan|NaN|inf)\b", text)


def band(shown: str) -> str:
    """The band a shown percentage reads as (the edges as Near decides them)."""
    gap = Decimal(shown) / 100
    return ("agrees" if gap <= Decimal(repr(claims.AGREES)) else
            "close" if gap <= Decimal(repr(claims.CLOSE)) else "differs")


def contradictions(text: str) -> list[str]:
    """The band verdicts in text whose shown percentage reads as another band."""
    return [m[0] for m in NEAR.finditer(text) if band(m[2]) != m[1]]


def unnamed(text: str) -> list[str]:
    """The band verdicts in text that do not name the paper value they are against."""
    return [v for v in re.findall(r"\b(?:agrees|close|differs) \([^)]*\)", text)
            if not NEAR.match(v)]


def check(text: str) -> None:
    assert not unfilled(text), unfilled(text)
    assert not contradictions(text), contradictions(text)
    assert not unnamed(text), unnamed(text)


def test_the_checks_catch_what_they_are_for():
    """The verdict and the unfilled placeholder the report once had."""
    assert contradictions("close (10 % below the paper's numerical ~10x)")
    assert unnamed("agrees (0% above the paper's 20 N)")
    assert unfilled("by more than DEPARTURE of a force signal's peak") == ["DEPARTURE"]
    assert unfilled("{{ x }}, None, nan N") == ["{{", "}}", "None", "nan"]


# ---- the claims' verdicts -----------------------------------------------------------------

NEAR_CLAIMS = [c for c in claims.CLAIMS if isinstance(c.verdict, claims.Near)]
# the band edges and their neighbours (9.96 % shown as 10 % would read as on the edge, 10.04 %
# as 10.0 % as agreeing), then a spread from far below to far above the paper's value
GAPS = [0.0996, 0.1, 0.1004, 0.105, 0.2997, 0.3, 0.304] + [g / 100 for g in range(-60, 61, 7)]


@pytest.mark.parametrize("fraction,shown", [(0.0996, "9.96 %"), (0.1, "10 %"), (0.1004, "10.04 %"),
                                            (0.105, "10.5 %"), (0.2997, "29.97 %"),
                                            (0.304, "30.4 %"), (0.25, "25 %")])
def test_a_gap_is_shown_on_its_side_of_every_band_edge(fraction, shown):
    assert claims.percent(fraction, edges=claims.BANDS) == shown


def test_a_signed_percentage_keeps_its_side_of_an_edge_too():
    assert claims.percent(-0.0996, 1, True, (claims.WEAK,)) == "-9.96 %"
    assert claims.percent(-0.18, 1, True, (claims.WEAK,)) == "-18.0 %"
    assert claims.percent(0.10000000000000009, edges=claims.BANDS) != "10 %"  # not on the edge
    assert claims.percent(np.float64(0.105), edges=claims.BANDS) == "10.5 %"  # a measure's type


@pytest.mark.parametrize("claim", NEAR_CLAIMS, ids=lambda c: c.key)
def test_every_band_verdict_names_its_paper_value_and_its_band(claim):
    rule = claim.verdict
    kind = rule.kind
    for gap in GAPS + [-g for g in GAPS]:
        values = ((rule.target * (1 + gap)) / rule.scale,)
        verdict = claim.verdict(values)
        check(verdict)
        found = NEAR.match(verdict)
        assert found, verdict
        assert found[4] == kind and f"the paper's {kind} {getattr(claim, f'paper_{kind}')}" in verdict
        # the band is the unrounded gap's, whatever the percentage shows
        off = abs(rule.gap(values))
        assert found[1] == ("agrees" if off <= claims.AGREES else
                            "close" if off <= claims.CLOSE else "differs"), verdict


def test_a_gap_exactly_on_an_edge_is_in_the_band_below_it():
    uniform = next(c for c in claims.CLAIMS if c.key == "uniform_wall")
    assert uniform.verdict((22.0,)).startswith("agrees (10 % above the paper's numerical ~20 N)")
    assert uniform.verdict((22.008,)).startswith("close (10.04 % above")


# ---- the design section -------------------------------------------------------------------

LOADINGS = ("solitary", "shock")


class Results:
    """What gather reads of the written scenes' runs: each one's comparison and summaries."""

    def __init__(self, comparisons, summaries):
        self.comparisons, self.summaries = comparisons, summaries

    def comparison(self, name):
        return self.comparisons[name]

    def summary(self, name, engine):
        return self.summaries[name][engine]


def design_case():
    """A made-up design study: the solitary loading's three best (rank 2 chaotic but agreeing
    to the end; rank 3 chaotic, agreeing only to its horizon and 31 % apart over the whole run,
    with its reference peak before the horizon), the shock's two best as ensembles (one with a
    two-sample test rejecting one distribution, one without a test); and its yardsticks."""
    config = {"yardsticks": {"double_container": "double_container_solitary",
                             "uniform_steel": "uniform_steel_solitary"}}
    orders = {"solitary": ["SSPSSSPPS", "SPPSSSSPS", "PSSSSSPPS"], "shock": ["SPSPSSSPS", "SSPPSSSPS"]}
    search = {"inventory": {"steel316": 6, "ptfe": 3}, "steel_on_the_wall": True, "loadings": {}}
    comparisons, summaries, ensembles = {}, {}, {}
    # per solitary rank: horizon (s), chaotic, difference to the horizon, over the whole run
    single = [(1e-3, False, 2e-13, 2e-13), (4e-4, True, 3e-12, 3e-12), (4e-4, True, 1e-11, 0.31)]
    for loading in LOADINGS:
        ensemble = ({"realisations": 4, "lammps_realisations": 2, "statistic": "median"}
                    if loading == "shock" else None)
        ranking = [{"rank": i + 1, "order": o, "arrangement": f"arrangement {i + 1}",
                    "wall_peak_N": 1.8 + 0.1 * i, "peak_late_in_window": False}
                   for i, o in enumerate(orders[loading])]
        names = [scene_name(loading, r["rank"]) for r in ranking] + [
            scene_name(loading, label) for label in config["yardsticks"]]
        for i, name in enumerate(names):
            horizon, chaotic, within, whole = single[i] if loading == "solitary" and i < 3 \
                else (1e-3, False, 1e-13, 1e-13)
            comparisons[name] = {"predictability_horizon_s": horizon, "chaotic": chaotic,
                                 "wall_peak_within_horizon_relative_difference": within,
                                 "wall_peak_relative_difference": whole}
            peak = 1.8 + 0.1 * i
            summaries[name] = {"reference": {"wall_peak_N": peak, "wall_peak_time_s": 3e-4},
                               "lammps": {"wall_peak_N": peak * (1 + whole),
                                          "wall_peak_time_s": 3e-4}}
            if ensemble:
                record = {"reference": {"statistic_N": peak,
                                        "statistic_on_lammps_realisations_N": peak * 1.01},
                          "lammps": {"statistic_N": peak * 1.02}}
                if i != 1:  # the second has too few LAMMPS realisations for a test
                    p = 0.01 if i == 0 else 0.6
                    record["same_distribution"] = {"mann_whitney_p": p, "kolmogorov_smirnov_p": 0.5}
                ensembles[name] = record
        search["loadings"][loading] = {
            "base_scene": f"double_container_{loading}", "window_s": 1e-3, "ensemble": ensemble,
            "candidates": 31, "chain_runs": 37, "kernel_s": 0.3, "jobs_wall_clock_s": 1.5,
            "candidates_per_s": {"evaluation": 90.0, "kernel": 103.3,
                                 "chain_runs_per_kernel_s": 123.3},
            "objective": "wall_peak",
            "space": {"orders": 56, "exhaustive": {"max_blocks": 4, "candidates": 16,
                                                   "closed_form": 16, "best": "P1-S5-P2-S1"}},
            "annealing": {"starts": 2, "replicas": 2, "sweeps": 4, "polish": True,
                          "temperature": {"initial": 0.2, "final": 0.01},
                          "starts_best": [{"arrangement": "S2-P1-S3-P2-S1", "objective": 1.8},
                                          {"arrangement": "S2-P1-S3-P1-S2", "objective": 1.85}],
                          "same_best": {"starts": 1}, "near_best": {"starts": 1, "tolerance_rel": 0.01},
                          "spread": {"lowest": 1.8, "highest": 1.85, "best": 1.8,
                                     "excess_rel": [0.0, 0.05 / 1.8],
                                     "largest_excess_rel": 0.05 / 1.8}},
            "ranking": ranking,
            "scenes": {name: {"timestep": {"used_timestep_s": 3.125e-8, "verified": True}}
                       for name in names}}
    return config, search, Results(comparisons, summaries), ensembles


@pytest.fixture
def design(tmp_path):
    """The made-up study gathered, written as design.json and rendered as the report does."""
    config, search, results, ensembles = design_case()
    gathered = design_results.gather(config, search, results, ensembles)
    record = {"search": search, **gathered, "ensembles": ensembles,
              "paragraph": design_results.paragraph(config, search, gathered)}
    del record["rows"]
    path = paths.design_file(tmp_path, paths.DESIGN_RECORD)
    path.parent.mkdir(parents=True)
    path.write_text(json.dumps(record))
    context = design_report.report_context(tmp_path, tmp_path / "report.md")
    return gathered, record, render("report_design.md.j2", {"design": context})


def test_the_design_section_says_what_the_engines_were_compared_on(design):
    gathered, record, text = design
    check(text)
    rows = {(r["loading"], r["rank"]): r for r in gathered["rows"]}
    # rank 3 agrees to its horizon and not over the run: the row and the paragraph say both
    parted = rows["solitary", 3]
    assert parted["agree_to_horizon"] and parted["parted_after_horizon"]
    assert parted["whole_run_difference"] == 0.31
    line = next(x for x in text.splitlines() if x.startswith("| 3 | arrangement 3 |"))
    assert ("1.0e-11 up to the horizon (0.40 ms), 3.1e-01 over the whole run: an engine's peak "
            "is past the horizon") in line
    assert ("rank 3 is chaotic within the window with a wall peak after the predictability "
            "horizon, so the engines agree on the wall peak only up to the horizon (rank 3: "
            "1.0e-11 up to it, 3.1e-01 over the whole run)") in " ".join(record["paragraph"])
    # a chaotic rank agreeing to the end is not flagged; a predictable one shows one number
    assert not design_results.past_horizon(rows["solitary", 2])
    assert next(x for x in text.splitlines() if x.startswith("| 1 | arrangement 1 |")).count(
        "2.0e-13 |") == 1
    # the ensembles: a rejecting test and a missing one are said, not read as agreement
    assert rows["shock", 1]["agree_in_distribution"] is False
    assert rows["shock", 2]["agree_in_distribution"] is None
    assert "not one distribution (a p-value at most 0.05)" in text
    assert "no two-sample test (fewer than 2 LAMMPS realisations)" in text


def test_the_design_section_states_the_starts_spread_and_the_best_from_the_record(design):
    _, record, text = design
    check(text)
    # the made-up starts ended on 1.8 and 1.85 N, the best 1.8 N; its reference wall peak 1.8 N
    # against the double container's 2.1 N (the fourth scene's 1.8 + 0.3): 0.857 x
    assert ("the 2 starts ended between 1.8 and 1.85 N (at most 2.8% above the best): 1 on the "
            "overall best and 1 within 1% of it. The best, arrangement 1, has 0.857 x the double "
            "container's wall peak in the reference (0.857 x in LAMMPS)."
            ) in " ".join(record["paragraph"])
    assert "90 candidates simulated per second of one core's evaluation" in " ".join(text.split())


def test_the_ranking_csv_names_what_each_agreement_was_judged_on(design):
    gathered, _, _ = design
    columns = set().union(*(r.keys() for r in design_results.arrays_for_csv(gathered["rows"])))
    assert {"agree_to_horizon", "whole_run_difference", "parted_after_horizon",
            "agree_in_distribution", "statistic_difference"} <= columns
    assert not {"agree", "relative_difference"} & columns  # a bare "agree" said too little


# ---- the disagreement studies -------------------------------------------------------------

CONFIG = yaml.safe_load(paths.DISAGREEMENTS_STUDY.read_text())


def alternating_result() -> dict:
    """Three readings of the alternating chain against the double container, three
    realisations each: worse in every realisation, better, worse by the median only; one
    realisation's trapped energy not finite."""
    measures = alternating.efficiencies(8)
    readings = [{"name": "double_container", "label": "the claim's double container"}] + [
        {"name": r["name"], "label": r["label"]} for r in CONFIG["alternating"]["readings"][1:]]
    scales = (1.0, 1.3, 0.7, 1.01)
    loadings = {}
    for loading, claim in zip(common.LOADINGS, alternating.CLAIMS, strict=True):
        arrangements = {}
        for i, reading in enumerate(readings):
            arrangements[reading["name"]] = {}
            for name in measures:
                values = [scales[i] * f for f in (0.98, 1.0, 1.02)]
                if name == "trapped_energy" and i == 1:
                    values[0] = float("nan")
                arrangements[reading["name"]][name] = {"nominal": values[1], "values": values,
                                                       **alternating._spread(values)}
        compared = {}
        for reading in readings[1:]:
            found = alternating._compare(arrangements[reading["name"]],
                                         arrangements["double_container"], measures)
            found["wall_peak"]["claim_verdict"] = claim.verdict(
                (arrangements[reading["name"]]["wall_peak"]["median"],
                 arrangements["double_container"]["wall_peak"]["median"]))
            compared[reading["name"]] = found
        loadings[loading] = {"scenes": list(claim.scenes), "striker_mass_kg": 0.063,
                             "arrangements": arrangements, "compared": compared}
    result = {"claim": alternating.CLAIM.key, "statement": alternating.CLAIM.statement,
              "readings": readings,
              "measures": {n: {"short": m.short, "label": m.label, "unit": m.unit,
                               "scale": m.scale, "worse_when": "higher" if m.worse > 0 else "lower"}
                           for n, m in measures.items()},
              "realisations": {"count": 3, "striker_speed_spread": 0.01, "seed": 1},
              "loadings": loadings}
    result["conclusion"] = alternating.conclusion(result)
    return result


def gravity_result() -> dict:
    """Gravity's change of the wall peak on both sides of the weak edge (-9.96 %, -10.04 %)."""
    changes = [-0.2, -0.1004, -0.0996, -0.05]
    points = []
    for factor, change in zip((0.5, 1.0, 2.0, 4.0), changes, strict=True):
        peaks = (5.0 * factor * (1 + change), 5.0 * factor)
        points.append({"energy_factor": factor, "striker_speed_m_s": 0.28 * factor ** 0.5,
                       "incident_amplitude_N": 7.5 * factor,
                       "incident_amplitude_no_gravity_N": 7.45 * factor,
                       "wall_peak_N": peaks[0], "wall_peak_no_gravity_N": peaks[1],
                       "wall_peak_change": peaks[0] / peaks[1] - 1,
                       "incident_change": 0.007, "verdict": gravity.CLAIM.verdict(peaks)})
    amplitude = [p["incident_amplitude_N"] for p in points]
    start = common.weak_from(amplitude, [p["wall_peak_change"] for p in points], claims.WEAK)
    result = {"claim": gravity.CLAIM.key, "statement": gravity.CLAIM.statement,
              "scenes": list(gravity.CLAIM.scenes), "weak": claims.WEAK, "paper_amplitude_N": 8.0,
              "points": points, "weak_from_amplitude_N": start,
              "weak_from_energy_factor": common.interpolated(
                  [p["energy_factor"] for p in points], amplitude, start),
              "largest_incident_change": 0.007}
    result["conclusion"] = gravity.conclusion(result)
    return result


def precompression_result() -> dict:
    """The precompression claims at four added forces, the paper's 2.38 N among them."""
    points = []
    for force, peak, impulse, pulses in ((0.0, 2.23, 4.6e-4, 11), (1.0, 3.1, 2.6e-4, 14),
                                         (2.38, 2.38, 2.4e-4, 16), (4.0, 2.06, 1.7e-4, 16)):
        found = {}
        for c, values in zip(precompression.CLAIMS, ((peak, 2.23), (impulse, 4.6e-4),
                                                     (pulses, 11)), strict=True):
            verdict = c.verdict(values)
            found[c.key] = {"values": list(values), "verdict": verdict,
                            "holds": common.holds(verdict)}
        points.append({"added_force_N": force, "claims": found})
    result = {"claim": precompression.CLAIMS[0].key, "statement": precompression.CLAIMS[0].statement,
              "claims": {c.key: c.statement for c in precompression.CLAIMS},
              "scenes": list(precompression.CLAIMS[0].scenes), "timestep_s": 1.25e-8,
              "beads": [1], "paper_force_N": 2.38, "points": points}
    result["conclusion"] = precompression.conclusion(result)
    return result


def speed_point(factor: float, speed: float, amplitude: float) -> dict:
    """steel_speed.speed_point's record, from its numbers; two sensor pairs."""
    values = (speed, amplitude, speed * 0.97)
    pairs = [{"beads": [a, b], "speed_m_s": speed * k,
              "verdict": steel_speed.CLAIM.verdict((speed * k, amplitude, speed))}
             for (a, b), k in (((4, 10), 1.0), ((2, 6), 0.95))]
    return {"energy_factor": factor, "speed_m_s": speed, "amplitude_N": amplitude,
            "formula_m_s": values[2], "verdict": steel_speed.CLAIM.verdict(values), "pairs": pairs}


def steel_speed_result() -> dict:
    """The steel speed over three striker energies and the two interpolated runs."""
    points = [speed_point(0.02, 359.0, 0.7), speed_point(0.3, 393.0, 3.6),
              speed_point(1.0, 515.0, 7.48)]
    result = {"claim": steel_speed.CLAIM.key, "statement": steel_speed.CLAIM.statement,
              "scene": steel_speed.CLAIM.scenes[0], "measured_m_s": 357.0, "paper_amplitude_N": 8.0,
              "output_interval_s": 5e-7, "points": points, "nominal": points[-1],
              "at_paper_amplitude": speed_point(1.12, 519.0, 8.0),
              "at_measured_speed": speed_point(0.0177, 357.5, 0.68), "formula_force_N": 1.35,
              "amplitude_verdict": steel_speed.INCIDENT.verdict((0.68,))}
    result["conclusion"] = steel_speed.conclusion(result)
    return result


RESULTS = {"alternating": alternating_result, "gravity": gravity_result,
           "precompression": precompression_result, "steel_speed": steel_speed_result}


@pytest.fixture
def section(tmp_path):
    """Every study's made-up result, written where the pipeline writes it and rendered as the
    report's section."""
    assert set(RESULTS) == set(disagreements.STUDIES)
    found = {}
    for name, make in RESULTS.items():
        found[name] = {**make(), "runs": 2, "wall_clock_s": 1.0}
        path = paths.disagreement(tmp_path, name)
        path.parent.mkdir(exist_ok=True)
        path.write_text(json.dumps(found[name]))
    context = disagreements_report.context(tmp_path, tmp_path / "report.md")
    return found, render("report_disagreements.md.j2", {"disagreements": context})


def test_the_disagreement_studies_prose_is_filled_in(section):
    results, text = section
    check(text)
    for name, result in results.items():
        assert f"**Conclusion.** {result['conclusion']}" in text, name


def test_every_reading_is_defined_before_its_name_is_used(section):
    results, text = section
    result = results["alternating"]
    start = text.index("### The alternating chain")
    body = text[start:text.index("### ", start + 4)]
    for reading in result["readings"]:
        name = alternating.named(reading["name"])
        definition = f"- {name}: {reading['label']}"
        assert definition in body, definition
        assert body.index(definition) == body.index(name) - 2  # its first use is its definition
    # a quoted name, not an apostrophe ("the double container's")
    quoted = set(re.findall(r"(?<!\w)'[^']+'(?!\w)", result["conclusion"]))
    assert quoted and quoted <= {alternating.named(r["name"]) for r in result["readings"]}


def test_the_gravity_table_shows_each_change_on_its_side_of_the_weak_edge(section):
    results, _ = section
    for row in gravity.table(results["gravity"])["rows"]:
        weak = abs(Decimal(row["wall_change"].removesuffix(" %"))) < Decimal(repr(claims.WEAK)) * 100
        assert weak == (row["verdict"] == "agrees"), row


def test_the_steel_speed_table_names_the_value_its_verdicts_are_against(section):
    _, text = section
    assert "claim's verdict (against the paper's experimental 357 m/s)" in text


def test_the_methods_the_report_quotes_name_no_bare_constant_and_no_heading_twice():
    from analysis.report.document import METHODS, method_text
    for name, function in METHODS:
        text = method_text(name, function)
        valued = re.sub(r"\b[A-Z][A-Z0-9_]{2,} \([^)]*\)", "", text)  # NAME (value): filled
        bare = [w for w in re.findall(r"\b[A-Z][A-Z0-9_]{3,}\b", valued) if w not in ACRONYMS]
        assert not bare, (name, bare)  # (a docstring may say NaN: it is a value there)
        assert not text.lower().startswith(name.lower() + ":"), name
