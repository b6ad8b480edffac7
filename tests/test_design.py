"""The design search (analysis.paper.design): its exhaustive space is the closed form's, every
candidate keeps steel on the wall, a written scene re-runs to its wall peak, the annealing is
reproducible, and a bad study file is one line naming the file and the key."""

import math
import subprocess
import sys

import pytest
import yaml

from analysis import paths
from analysis.engines import reference
from analysis.errors import InputError
from analysis.measure import observables
from analysis.model import chain
from analysis.paper import design
from analysis.setup import scenes

# A tiny study: 6 steel + 3 PTFE, a 1 ms window (the wave reaches the wall of 9 beads in
# ~0.2 ms), few annealing steps: seconds, not minutes.
TINY = {"inventory": [{"material": "steel316", "count": 6}, {"material": "ptfe", "count": 3}],
        "base_scene": "double_container_solitary", "window": {"stop_time": 1.0e-3},
        "objective": "wall_peak", "steel_on_the_wall": True, "exhaustive": {"max_blocks": 4},
        "annealing": {"starts": 3, "iterations": 8, "seed": 5,
                      "temperature": {"initial": 0.2, "final": 0.01}},
        "best": 5}


def write_study(tmp_path, data=TINY, name="design.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    folder = tmp_path_factory.mktemp("design")
    config = design.load_config(write_study(folder))
    return config, design.study(config, folder / "out"), folder / "out"


def brute_force(n_stiff, n_soft, max_blocks, wall):
    """Every order of the beads (itertools over positions), kept if it has few enough blocks."""
    from itertools import combinations
    n, found = n_stiff + n_soft, set()
    for soft in combinations(range(n), n_soft):
        order = "".join("P" if i in soft else "S" for i in range(n))
        if len(design.blocks(order)) <= max_blocks and (not wall or order[-1] == "S"):
            found.add(order)
    return found


@pytest.mark.parametrize("n_stiff, n_soft, max_blocks, wall",
                         [(6, 3, 4, True), (5, 4, 9, True), (5, 4, 9, False), (22, 10, 5, True)])
def test_the_exhaustive_space_is_the_closed_forms_sum_of_compositions(n_stiff, n_soft, max_blocks,
                                                                      wall):
    listed = list(design.block_arrangements(n_stiff, n_soft, max_blocks, wall))
    assert len(listed) == len(set(listed))  # each arrangement once
    assert len(listed) == design.count_block_arrangements(n_stiff, n_soft, max_blocks, wall)
    assert all(o.count("S") == n_stiff and o.count("P") == n_soft for o in listed)
    if n_stiff + n_soft <= 9:  # every order with few enough blocks, by brute force
        assert set(listed) == brute_force(n_stiff, n_soft, max_blocks, wall)
    if max_blocks >= n_stiff + n_soft:  # no limit: all orders
        assert len(listed) == design.count_orders(n_stiff, n_soft, wall)


def test_the_default_space_is_the_one_the_note_states():
    # 22 + 10, steel on the wall, at most 5 blocks: 1 + 21 + 9*21 + C(21,2)*9 = 2101
    assert design.count_block_arrangements(22, 10, 5, True) == 1 + 21 + 9 * 21 + math.comb(21, 2) * 9
    assert design.count_orders(22, 10, True) == math.comb(31, 10)


def test_steel_is_on_the_wall_in_every_candidate(tiny):
    config, record, _ = tiny
    evaluated = list(design.block_arrangements(6, 3, 4, True))
    assert all(o[-1] == "S" for o in evaluated)
    assert all(b["order"][-1] == "S" for b in record["best"])
    assert all(s["arrangement"].split("-")[-1].startswith("S")
               for s in record["annealing"]["starts_best"])
    import numpy as np
    rng = np.random.default_rng(0)
    order = design.random_order(rng, 6, 3, True)
    for _ in range(500):  # every move keeps the bottom bead and the inventory
        order = design.propose(rng, order, True)
        assert order[-1] == "S" and order.count("P") == 3


def test_a_written_scene_loads_and_reruns_to_its_wall_peak(tiny):
    config, record, out = tiny
    assert record["verified"]
    assert len(record["best"]) == 5
    for best in record["best"]:
        path = out / f"{best['name']}.yaml"
        scene = scenes.load(path)
        assert design.label("".join(("S" if s.material.name == "steel316" else "P") * s.count
                                    for s in scene.chain)) == best["arrangement"]
        traj = reference.simulate(chain.build(scene), keep_trajectory=False)
        # exact: the batched kernel is the single-chain kernel's arithmetic, and the file
        # holds every number of the candidate's scene (repr floats)
        assert observables.step_wall_peak(traj)[0] == best["wall_peak_N"]
        assert best["verification"]["relative_difference"] == 0.0


def test_the_written_scene_runs_through_the_command_line(tiny, tmp_path):
    _, record, out = tiny
    path = out / f"{record['best'][0]['name']}.yaml"
    done = subprocess.run([sys.executable, "-m", "analysis", "simulate", str(path), "--out",
                           str(tmp_path / "run")], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    import json
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["wall_peak_N"] == pytest.approx(record["best"][0]["wall_peak_N"], rel=1e-12)  # JSON


def test_the_annealing_with_a_fixed_seed_is_reproducible(tiny, tmp_path):
    config, record, _ = tiny
    again = design.anneal(config, design.Evaluator(config, threads=1))
    assert [design.label(o) for o in again["best"]] == \
        [s["arrangement"] for s in record["annealing"]["starts_best"]]
    assert [abs(v) for v in again["best_signed"]] == \
        [s["objective"] for s in record["annealing"]["starts_best"]]  # exact: same runs


def test_the_ranking_beats_or_matches_every_evaluated_candidate(tiny):
    _, record, _ = tiny
    peaks = [b["wall_peak_N"] for b in record["best"]]
    assert peaks == sorted(peaks)
    assert record["space"]["exhaustive"]["best_values"]["wall_peak_N"] >= peaks[0]
    assert record["candidates_simulated"] >= record["space"]["exhaustive"]["candidates"]


@pytest.mark.parametrize("change, key", [
    (lambda d: d.update(objectve="wall_peak"), "(top level)"),
    (lambda d: d["annealing"].update(seeds=3), "annealing"),
    (lambda d: d.update(objective="speed"), "objective"),
    (lambda d: d.update(best=3), "best"),
    (lambda d: d.update(base_scene="no_such_scene"), "base_scene"),
    (lambda d: d["inventory"][1].update(material="unobtainium"), "inventory[1].material"),
])
def test_a_bad_study_key_is_one_line_naming_the_file_and_key(tmp_path, change, key):
    data = yaml.safe_load(yaml.safe_dump(TINY))
    change(data)
    path = write_study(tmp_path, data)
    with pytest.raises(InputError) as error:
        design.load_config(path)
    message = str(error.value)
    assert "\n" not in message and str(path) in message and key in message


def test_the_cli_reports_a_bad_study_in_one_line(tmp_path):
    data = yaml.safe_load(yaml.safe_dump(TINY))
    data["window"]["stop_tme"] = 1.0
    path = write_study(tmp_path, data)
    done = subprocess.run([sys.executable, "-m", "analysis", "design", "--config", str(path),
                           "--out-dir", str(tmp_path / "out")], capture_output=True, text=True)
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and str(path) in lines[0] and "window" in lines[0]


def test_the_default_study_validates():
    config = design.load_config(paths.DESIGN_STUDY)
    assert config["stiff"].material.name == "steel316" and config["stiff"].count == 22
    assert config["base"].run.duration == pytest.approx(1e-2, rel=1e-15)  # the window, as given
