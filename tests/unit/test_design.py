"""The design search (analysis.studies.design.space, design_search): its exhaustive space is the
closed form's and its jobs split it exactly, every candidate keeps steel on the wall, a
written scene re-runs to the search's values, an ensemble loading judges common draws, the
annealing is reproducible, and a bad study file is one line naming the file and the key."""

import math
import subprocess
import sys

import numpy as np
import pytest
import yaml

from analysis import paths
from analysis.engines import reference
from analysis.errors import InputError
from analysis.measure import observables
from analysis.setup import scenes
from analysis.studies.design import search as design_search
from analysis.studies.design import space as design
from tests.helpers import TINY_DESIGN, write_study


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


def test_the_jobs_split_the_exhaustive_space_exactly(tiny_design):
    config, search, _, parts = tiny_design
    for loading, spec in config["loadings"].items():
        space = list(design.block_arrangements(6, 3, spec["exhaustive"]["max_blocks"], True))
        batches = [p for p in parts if p["loading"] == loading and p["kind"] == "exhaustive"]
        listed = [o for p in batches for o in p["candidates"]]
        assert sorted(listed) == sorted(space)  # every arrangement once, in some batch
        assert all(len(p["candidates"]) <= spec["exhaustive"]["batch"] for p in batches)
        assert search["loadings"][loading]["space"]["exhaustive"]["candidates"] == len(space)


def test_a_merge_refuses_a_missing_job(tiny_design):
    config, _, _, parts = tiny_design
    with pytest.raises(InputError, match="000 missing"):
        design_search.merge(config, "solitary", [p for p in parts if p["job"] != "000"])


def test_steel_is_on_the_wall_in_every_candidate(tiny_design):
    config, search, _, parts = tiny_design
    assert all(o[-1] == "S" for p in parts for o in p["candidates"])
    for merged in search["loadings"].values():
        assert all(b["order"][-1] == "S" for b in merged["ranking"])
        assert all(s["arrangement"].split("-")[-1].startswith("S")
                   for s in merged["annealing"]["starts_best"])
    rng = np.random.default_rng(0)
    order = design_search.random_order(rng, 6, 3, True)
    for _ in range(500):  # every move keeps the bottom bead and the inventory
        order = design_search.propose(rng, order, True)
        assert order[-1] == "S" and order.count("P") == 3


def test_the_written_scenes_load_and_rerun_to_the_search_values(tiny_design):
    config, search, out, _ = tiny_design
    for loading, merged in search["loadings"].items():
        assert len(merged["ranking"]) == 5
        for row in merged["ranking"]:
            name = design.scene_name(loading, row["rank"])
            scene = scenes.load(out / "scenes" / f"{name}.yaml")
            assert design.label("".join(("S" if s.material.name == "steel316" else "P") * s.count
                                        for s in scene.chain)) == row["arrangement"]
            assert merged["scenes"][name]["reproduces_search"] is True
            # the file's timestep is the recommended one; at the search's timestep it gives the
            # search's value to the bit (the batched kernel is the single-chain kernel's
            # arithmetic and the file holds every number of the candidate, as repr floats)
            assert scene.run.timestep == merged["scenes"][name]["timestep"]["used_timestep_s"]
            model = design.models(config, loading, scene.with_run(timestep=merged["timestep_s"]))
            peaks = [observables.step_wall_peak(reference.simulate(m, keep_trajectory=False))[0]
                     for m in model]
            assert peaks == row.get("wall_peak_N_realisations", [row["wall_peak_N"]])
        for label in config["yardsticks"]:
            assert (out / "scenes" / f"{design.scene_name(loading, label)}.yaml").is_file()


def test_an_ensemble_loading_judges_the_median_of_the_same_draws(tiny_design):
    config, search, _, parts = tiny_design
    values = {o: v for p in parts if p["loading"] == "shock" for o, v in p["candidates"].items()}
    first, second = list(values)[:2]
    for v in (values[first], values[second]):
        assert v["wall_peak_N"] == float(np.median(v["wall_peak_N_realisations"]))
    # the same striker-speed draws for every arrangement (common random numbers)
    speeds = [[m.velocity[0] for m in design.models(config, "shock", design.scene_of(
        config, "shock", o))] for o in (first, second)]
    assert speeds[0] == speeds[1] and len(set(speeds[0])) == 4


def test_the_annealing_with_a_fixed_seed_is_reproducible(tiny_design):
    config, search, _, _ = tiny_design
    spec = config["loadings"]["solitary"]["annealing"]
    for start in search["loadings"]["solitary"]["annealing"]["starts_best"]:
        again = design_search.temper(spec, start["start"],
                                     design_search.Evaluator(config, "solitary", threads=1), 6, 3)
        assert again["best"] == start["best"]
        assert again["signed"] == start["objective"]  # exact: same runs (wall peak: sign +1)
        assert again["tempered"] == start["tempered"]


def test_the_ranking_beats_or_matches_every_evaluated_candidate(tiny_design):
    _, search, _, parts = tiny_design
    for loading, merged in search["loadings"].items():
        peaks = [b["wall_peak_N"] for b in merged["ranking"]]
        assert peaks == sorted(peaks)
        every = [v["wall_peak_N"] for p in parts if p["loading"] == loading
                 for v in p["candidates"].values()]
        assert peaks[0] == min(every)
        assert merged["candidates"] == len({o for p in parts if p["loading"] == loading
                                            for o in p["candidates"]})


@pytest.mark.parametrize("change, key", [
    (lambda d: d.update(objectve="wall_peak"), "(top level)"),
    (lambda d: d["loadings"]["solitary"]["annealing"].update(seeds=3), "annealing"),
    (lambda d: d.update(objective="speed"), "objective"),
    (lambda d: d.update(best=3), "best"),
    (lambda d: d["loadings"]["solitary"].update(base_scene="no_such_scene"),
     "loadings.solitary.base_scene"),
    (lambda d: d["yardsticks"].update(double_container="no_such_scene"), "yardsticks.double_container"),
    (lambda d: d["inventory"][1].update(material="unobtainium"), "inventory[1].material"),
    (lambda d: d["loadings"]["solitary"]["window"].update(stop_time=1.0e-7),
     "loadings.solitary.window.stop_time"),
    (lambda d: d["loadings"]["shock"]["ensemble"].update(statistic="mode"), "statistic"),
    # a window that ends before any pulse reaches the wall: every wall peak 0
    (lambda d: d["loadings"]["solitary"]["window"].update(stop_time=2.5e-5),
     "loadings.solitary.window.stop_time"),
    # one steel bead, kept on the wall: the moves would have no stiff bead to move
    (lambda d: d["inventory"][0].update(count=1), "inventory[0].count"),
    # 10^4 realisations of each of 2 x 10^6 tempering proposals: thousands of hours
    (lambda d: d["loadings"]["shock"].update(ensemble={"realisations": 10000, "statistic": "median",
                                                       "lammps_realisations": 2}) or
     d["loadings"]["shock"]["annealing"].update(sweeps=1_000_000),
     "loadings.shock.exhaustive.max_blocks"),
])
def test_a_bad_study_key_is_one_line_naming_the_file_and_key(tmp_path, change, key):
    data = yaml.safe_load(yaml.safe_dump(TINY_DESIGN))
    change(data)
    path = write_study(tmp_path, data)
    with pytest.raises(InputError) as error:
        design.load_config(path)
    message = str(error.value)
    assert "\n" not in message and str(path) in message and key in message


def test_the_cli_reports_a_bad_study_or_job_in_one_line(tmp_path):
    data = yaml.safe_load(yaml.safe_dump(TINY_DESIGN))
    data["loadings"]["solitary"]["window"]["stop_tme"] = 1.0
    bad = write_study(tmp_path, data)
    good = write_study(tmp_path, TINY_DESIGN, "good.yaml")
    for path, loading, words in ((bad, "solitary", "window"), (good, "pendulum", "--loading")):
        done = subprocess.run([sys.executable, "-m", "analysis", "design-job", "--config",
                               str(path), "--loading", loading, "--job", "000", "--out",
                               str(tmp_path / "part.json")], capture_output=True, text=True)
        assert done.returncode == 2
        lines = done.stderr.strip().splitlines()
        assert len(lines) == 1 and str(path) in lines[0] and words in lines[0]
        assert not (tmp_path / "part.json").exists()


@pytest.mark.parametrize("command, words", [
    (["design-rank", "--parts", "{tmp}/no_such_part.json", "--out-dir", "{tmp}/out"], "--parts"),
    (["design-ensemble", "{scene}", "--loading", "solitary", "--out", "{tmp}/out/e.json"],
     "no loading 'solitary' with an ensemble"),
])
def test_the_other_design_commands_refuse_bad_arguments_in_one_line(tmp_path, command, words):
    good = write_study(tmp_path, TINY_DESIGN, "good.yaml")
    scene = paths.scene_file("double_container_solitary")
    args = [a.format(tmp=tmp_path, scene=scene) for a in command]
    done = subprocess.run([sys.executable, "-m", "analysis", *args, "--config", str(good)],
                          capture_output=True, text=True)
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and words in lines[0]
    assert not (tmp_path / "out").exists()  # nothing written


def test_the_default_study_validates():
    config = design.load_config(paths.DESIGN_STUDY)
    assert config["stiff"].material.name == "steel316" and config["stiff"].count == 22
    for spec in config["loadings"].values():
        assert spec["base"].run.duration == pytest.approx(1e-2, rel=1e-15)  # the window, as given
    jobs = design.jobs(config)
    # 57 541 arrangements of at most 7 blocks in batches of 2000 (29, the last of 1541), then
    # one job per start
    assert jobs["solitary"] == [f"{b:03d}" for b in range(29)] + [f"anneal_{k}" for k in range(8)]
