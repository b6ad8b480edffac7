"""The disagreement studies (the registry analysis.studies.disagreements and a module per study):
their measurements on cases with known answers, their conclusions written from the numbers,
their configuration's errors, the registry, and the report section they fill."""

import copy
import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from analysis import paths
from analysis.cli import main
from analysis.errors import InputError
from analysis.paper import claims
from analysis.studies import disagreements
from analysis.studies.disagreements import common, gravity, precompression, steel_speed
from analysis.studies.disagreements import report as disagreements_report
from analysis.templating import render

CONFIG = yaml.safe_load(paths.DISAGREEMENTS_STUDY.read_text())

# A small configuration of every study: a handful of runs each, so the whole set runs in
# seconds (the paper's scenes, their own timesteps and durations).
TINY = {
    "alternating": {"readings": CONFIG["alternating"]["readings"][:2],
                    "realisations": {"count": 2, "striker_speed_spread": 0.01, "seed": 1},
                    "bottom_beads": 8},
    "gravity": {"energy_factors": {"smallest": 0.3, "largest": 30.0, "count": 3}},
    "precompression": {"forces": {"smallest": 0.0, "largest": 0.0, "count": 2}},
    "steel_speed": {"energy_factors": {"smallest": 0.01, "largest": 3.0, "count": 3},
                    "sensor_pairs": [[4, 10], [2, 6]]},
}


def write_config(folder: Path, data: dict) -> Path:
    path = Path(folder) / "disagreements.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


# ---- measurements with known answers ------------------------------------------------------

def test_steel_speed_on_a_uniform_chain_agrees_with_nesterenko(make_scene):
    """The steel-speed study's measurement (the claim's time of flight at the pulse peak,
    beads 4 to 10) on 32 steel beads without gravity, at three striker speeds: the speed
    Nesterenko's formula gives for the pulse's peak contact force."""
    for velocity in (0.1, 0.28, 0.8):
        scene = make_scene(chain=[{"material": "steel316", "count": 32, "mass": 0.45e-3}],
                           striker={"material": "al2o3", "mass": 0.47e-3, "velocity": velocity},
                           wall={"material": "steel316"}, sensors={"top": 4},
                           run={"duration": 3e-4, "timestep": 1e-8, "output_interval": 5e-7})
        point = steel_speed.speed_point(common.simulate(scene), 1.0, [(4, 10)])
        # 3 %: the formula's 0.68 and its long-wave approximation (1-2 % for the discrete
        # chain) and the peak times read at 0.5 us samples of a ~55 us flight (1 %).
        assert point["speed_m_s"] == pytest.approx(point["formula_m_s"], rel=0.03)
        assert point["pairs"][0]["speed_m_s"] == point["speed_m_s"]  # the claim's own pair


def test_the_formula_force_inverts_nesterenkos_formula():
    scene = common.load_scene("single_container_solitary")
    force = steel_speed.formula_force(scene, 357.0)
    steel = scene.chain[0].material
    speed = claims.hertz.solitary_wave_speed(steel.youngs_modulus, steel.poisson_ratio,
                                             steel.density, scene.bead_diameter, force)
    assert speed == pytest.approx(357.0, rel=1e-9)  # brentq's rtol 1e-12, with margin


def test_gravitys_effect_on_the_wall_peak_shrinks_as_the_striker_energy_grows():
    result = gravity.run(TINY["gravity"])
    change = [abs(p["wall_peak_change"]) for p in result["points"]]
    # pytest's default 1e-6: log-spaced factors (3 from 0.3 to 30, and the paper's 1.0) differ
    # from their decimal values by round-off of the powers only
    assert [p["energy_factor"] for p in result["points"]] == pytest.approx([0.3, 1.0, 3.0, 30.0])
    assert change == sorted(change, reverse=True) and change[-1] < change[0]
    # The paper's energy is the claims table's comparison, verdict included.
    nominal = next(p for p in result["points"] if p["energy_factor"] == 1.0)
    assert nominal["verdict"] == gravity.CLAIM.verdict((nominal["wall_peak_N"],
                                                        nominal["wall_peak_no_gravity_N"]))
    # The onset of "weak" lies between the last sweep point above the threshold and the next.
    above = [p["incident_amplitude_N"] for p in result["points"]
             if abs(p["wall_peak_change"]) >= claims.WEAK]
    below = [p["incident_amplitude_N"] for p in result["points"]
             if abs(p["wall_peak_change"]) < claims.WEAK]
    assert max(above) < result["weak_from_amplitude_N"] < min(below)
    assert f"{result['weak_from_amplitude_N']:.1f} N" in result["conclusion"]


def test_zero_added_force_gives_the_plain_double_containers_numbers_exactly():
    """At 0 N the precompressed scene is the plain double container (same timestep): every
    precompression claim's two values are the same to the last bit, so none holds."""
    result = precompression.run(TINY["precompression"])
    assert [p["added_force_N"] for p in result["points"]] == [0.0, result["paper_force_N"]]
    for found in result["points"][0]["claims"].values():
        assert found["values"][0] == found["values"][1]
        assert not found["holds"]


def test_the_claims_own_reading_of_alternating_is_the_claims_scene():
    """The first reading rebuilds alternating_shock's chain exactly (its runs are the claims
    table's); the soft-section reading keeps 8 steel beads at each end, joining the last
    alternating steel bead to them."""
    scene = common.load_scene("alternating_shock")
    readings = {r["name"]: r for r in CONFIG["alternating"]["readings"]}
    assert common.reading_chain(readings["all_32_steel_top"], scene) == scene.chain
    soft = common.reading_chain(readings["soft_section"], scene)
    assert sum(s.count for s in soft) == 32
    assert [soft[0].count, soft[-1].count] == [8, 9]
    assert {s.material.name for s in soft[1:-1] if s.count == 1} == {"steel316", "ptfe"}
    same = common.reading_chain(readings["same_beads"], scene)
    counts = {m: sum(s.count for s in same if s.material.name == m) for m in ("steel316", "ptfe")}
    assert counts == {"steel316": 22, "ptfe": 10}  # the double container's beads


def test_interpolation_and_onset_on_known_curves():
    xs = [1.0, 2.0, 4.0, 8.0]
    # a power law is a straight line in log-log: interpolation is exact (1e-12: round-off of
    # the logarithms and powers)
    assert common.interpolated(xs, [x ** (1 / 6) for x in xs], 3.0 ** (1 / 6)) == \
        pytest.approx(3.0, rel=1e-12)
    assert common.interpolated(xs, [1.0, 2.0, 3.0, 4.0], 10.0) is None
    # |change| 0.2 at x = 2, 0.05 at x = 4: 0.1 two thirds of the way in log x (1e-12: as above)
    assert common.weak_from(xs, [-0.3, -0.2, -0.05, -0.01], 0.1) == \
        pytest.approx(2.0 ** (5 / 3), rel=1e-12)
    assert common.weak_from(xs, [0.01] * 4, 0.1) == 1.0
    assert common.weak_from(xs, [0.3] * 4, 0.1) is None
    assert common.spans(xs, [True, True, False, True], "N") == "1-2 N and 8 N"


# ---- conclusions follow the numbers -------------------------------------------------------

def gravity_result(changes, amplitudes, paper=8.0):
    points = [{"energy_factor": f, "incident_amplitude_N": a, "wall_peak_change": c,
               "incident_change": 0.005} for f, a, c in zip((0.5, 1.0, 2.0), amplitudes,
                                                             changes, strict=True)]
    start = common.weak_from(amplitudes, changes, claims.WEAK)
    return {"weak": claims.WEAK, "paper_amplitude_N": paper, "points": points,
            "weak_from_amplitude_N": start, "weak_from_energy_factor": 1.0,
            "largest_incident_change": 0.005}


def test_the_gravity_conclusion_says_what_the_numbers_say():
    weak_at_paper = gravity.conclusion(gravity_result([-0.2, -0.05, -0.02], [4.0, 8.0, 16.0]))
    assert "reconcile the model" in weak_at_paper and "no amplitude" not in weak_at_paper
    strong = gravity.conclusion(gravity_result([-0.3, -0.2, -0.05], [4.0, 8.0, 16.0]))
    assert "no amplitude near the paper's" in strong and "-20.0 %" in strong
    never = gravity.conclusion(gravity_result([-0.3, -0.2, -0.15], [4.0, 8.0, 16.0]))
    assert "up to the strongest striker swept" in never


def precompression_result(peaks, impulses, forces=(0.0, 1.0, 2.38, 4.0)):
    keys = disagreements.STUDIES["precompression"]
    points = []
    for force, peak, impulse in zip(forces, peaks, impulses, strict=True):
        values = {keys[0]: (peak, peaks[0]), keys[1]: (impulse, impulses[0]), keys[2]: (1, 1)}
        points.append({"added_force_N": force, "claims": {
            k: {"values": list(v), "holds": v[0] < v[1] if k != keys[2] else False}
            for k, v in values.items()}})
    return {"claims": {k: k for k in keys}, "points": points, "paper_force_N": 2.38}


def test_the_precompression_conclusion_says_what_the_numbers_say():
    at_paper = precompression.conclusion(
        precompression_result([2.0, 1.9, 1.8, 1.7], [1.0, 0.9, 0.8, 0.7]))
    assert "the paper's added force reconciles" in at_paper
    above = precompression.conclusion(
        precompression_result([2.0, 2.5, 2.2, 1.7], [1.0, 0.9, 0.8, 0.7]))
    assert "from 4 N up" in above and "of the impulse, holds" in above
    never = precompression.conclusion(
        precompression_result([2.0, 2.5, 2.2, 2.1], [1.0, 1.1, 1.2, 1.3]))
    assert "no added force swept reconciles" in never and "not lower either" in never


# ---- the configuration --------------------------------------------------------------------

def test_the_configuration_rejects_an_unknown_key_in_one_line(tmp_path, capsys):
    bad = copy.deepcopy(CONFIG)
    bad["gravity"]["energy_factor"] = bad["gravity"].pop("energy_factors")
    path = write_config(tmp_path, bad)
    with pytest.raises(InputError, match="gravity") as caught:
        common.load_config(path)
    assert "\n" not in str(caught.value)
    assert main(["disagreements", "--config", str(path), "--results", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"error: {path}: gravity")


@pytest.mark.parametrize("change,key,words", [
    (lambda c: c["alternating"]["readings"][0]["chain"][0].update(alternate=["steel316", "gold"]),
     "alternating.readings[0].chain[0]", "no gold beads"),
    (lambda c: c["alternating"]["readings"][0]["chain"][0].update(count=20),
     "alternating.readings[0].chain", "fewer than"),
    (lambda c: c["steel_speed"].update(sensor_pairs=[[10, 4]]), "steel_speed.sensor_pairs[0]",
     "not two beads in order"),
    (lambda c: c["gravity"]["energy_factors"].update(smallest=50.0), "gravity.energy_factors",
     "is above largest"),
    (lambda c: c["precompression"]["forces"].update(smallest=6.0), "precompression.forces",
     "is above largest"),
])
def test_what_the_schema_cannot_check_is_refused_with_the_key(tmp_path, change, key, words):
    data = copy.deepcopy(CONFIG)
    change(data)
    with pytest.raises(InputError) as caught:
        common.load_config(write_config(tmp_path, data))
    assert f": {key}: " in str(caught.value) and words in str(caught.value)


# ---- the registry -------------------------------------------------------------------------

def test_the_studies_start_from_their_claims_scenes():
    names = disagreements.study_scenes()
    assert {"alternating_shock", "double_container_shock", "single_container_solitary",
            "double_container_precompressed_solitary"} <= set(names)
    assert all(paths.scene_file(n).is_file() for n in names)
    assert set(disagreements.STUDIES) == set(CONFIG)


def test_the_registry_names_exactly_the_study_modules():
    """Every module of the package but the registry, the shared code and the report section is
    a study of the registry, and each has its four functions and uses the registry's claims
    (the claim it examines first): the scenes the Snakefile gives the step are those it runs."""
    folder = Path(disagreements.__file__).parent
    modules = {p.stem for p in folder.glob("*.py")} - {"__init__", "common", "report"}
    assert set(disagreements.STUDIES) == modules
    for name, keys in disagreements.STUDIES.items():
        study = disagreements.module(name)
        assert study.__name__ == f"{disagreements.__name__}.{name}"
        for function in ("run", "conclusion", "figure", "table"):
            assert callable(getattr(study, function, None)), f"{name} has no {function}"
        assert tuple(c.key for c in study.CLAIMS) == keys, name
    with pytest.raises(KeyError):
        disagreements.module("nope")


def test_every_study_has_a_caption_and_a_schema_key():
    schema = json.loads((paths.SCHEMAS / common.SCHEMA).read_text())
    assert set(schema["properties"]) == set(schema["required"]) == set(disagreements.STUDIES)
    for name in disagreements.STUDIES:
        assert paths.caption(name).is_file(), name


def test_the_registry_is_light():
    """The Snakefile imports the registry when it is read: it must not import matplotlib,
    numba, scipy or the engines (a fresh interpreter's modules after importing it)."""
    code = ("import sys; from analysis.studies.disagreements import STUDIES, study_scenes; "
            "study_scenes(); print(' '.join(sys.modules))")
    loaded = set(subprocess.run([sys.executable, "-c", code], cwd=paths.REPO, check=True,
                                capture_output=True, text=True).stdout.split())
    heavy = {"matplotlib", "numba", "scipy", "analysis.engines.reference"}
    assert not heavy & loaded


# ---- the report section (filled by the step: tests/integration/test_disagreements.py) -----

def test_the_report_has_no_section_when_no_study_has_run(tmp_path):
    assert disagreements_report.context(tmp_path, tmp_path / "report.md") is None
    assert render("report_disagreements.md.j2", {"disagreements": None}).strip() == ""
