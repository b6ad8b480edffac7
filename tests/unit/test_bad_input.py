"""The bad-input catalogue. Every malformed scene or command line, and every unit slip
that makes running pointless, exits with status 2 and one line `error: FILE: KEY: problem;
fix: ...`, and writes nothing into --out (the slips that can still make sense to run are
warnings: tests/unit/test_unit_slips.py)."""

from pathlib import Path

import pytest
import yaml

from analysis import cli
from analysis.errors import InputError
from analysis.paths import SCENES
from analysis.setup import scenes
from tests.helpers import BASE, scene_data

WALL = {"wall": {"material": "steel316"}, "gravity": 9.81}


def _nested(key, value):
    """BASE with one nested key (a.b) set; value None removes it."""
    data = scene_data()
    outer, inner = key.split(".")
    if isinstance(data[outer], list):
        target = data[outer][0]
    else:
        target = data[outer]
    if value is None:
        target.pop(inner)
    else:
        target[inner] = value
    return data


# (id, scene data or raw YAML text, expected words in the error line)
SCENE_CASES = [
    ("unknown top key", scene_data(colour="red"), "colour"),
    ("unknown chain key", scene_data(chain=[{"material": "steel316", "count": 3, "size": 1}]),
     "size"),
    ("unknown striker key", _nested("striker.speed", 1.0), "speed"),
    ("unknown run key", _nested("run.steps", 10), "steps"),
    ("unknown wall key", scene_data(wall={"material": "steel316", "stiff": 1}), "stiff"),
    ("missing name", scene_data(name=None), "name"),
    ("missing bead_diameter", scene_data(bead_diameter=None), "bead_diameter"),
    ("missing chain", scene_data(chain=None), "chain"),
    ("missing striker", scene_data(striker=None), "striker"),
    ("missing sensors", scene_data(sensors=None), "sensors"),
    ("missing run", scene_data(run=None), "run"),
    ("missing timestep", _nested("run.timestep", None), "timestep"),
    ("missing striker mass", _nested("striker.mass", None), "mass"),
    ("missing count", _nested("chain.count", None), "count"),
    ("missing material", _nested("chain.material", None), "material"),
    ("diameter a string", scene_data(bead_diameter="big"), "bead_diameter"),
    ("count a string", _nested("chain.count", "eight"), "chain[0].count"),
    ("count 8.0", _nested("chain.count", 8.0), "chain[0].count"),
    ("count true", _nested("chain.count", True), "chain[0].count"),
    ("sensor 1.0", scene_data(sensors={"top": 1.0}), "sensors.top"),
    ("sensor a string", scene_data(sensors={"top": "one"}), "sensors.top"),
    ("sensor name with a space", scene_data(sensors={"top sensor": 1}), "sensors"),
    ("mass a string", _nested("striker.mass", "heavy"), "striker.mass"),
    ("gravity a list", scene_data(gravity=[9.81]), "gravity"),
    ("chain not a list", scene_data(chain={"material": "steel316", "count": 3}), "chain"),
    ("chain empty", scene_data(chain=[]), "chain"),
    ("sensors empty", scene_data(sensors={}), "sensors"),
    ("diameter 0", scene_data(bead_diameter=0.0), "bead_diameter"),
    ("diameter negative", scene_data(bead_diameter=-1.0), "bead_diameter"),
    ("count 0", _nested("chain.count", 0), "chain[0].count"),
    ("count negative", _nested("chain.count", -3), "chain[0].count"),
    ("bead mass 0", _nested("chain.mass", 0.0), "chain[0].mass"),
    ("striker mass 0", _nested("striker.mass", 0.0), "striker.mass"),
    ("drop height negative", scene_data(striker={"material": "al2o3", "mass": 1e-3,
                                                 "drop_height": -1.0}), "drop_height"),
    ("velocity negative", _nested("striker.velocity", -1.0), "striker.velocity"),
    ("gravity 0", scene_data(gravity=0.0), "gravity"),
    ("gravity negative", scene_data(gravity=-9.81), "gravity"),
    ("tip radius 0", _nested("striker.tip_radius", 0.0), "tip_radius"),
    ("duration 0", _nested("run.duration", 0.0), "run.duration"),
    ("timestep negative", _nested("run.timestep", -1e-8), "run.timestep"),
    ("output interval 0", _nested("run.output_interval", 0.0), "run.output_interval"),
    ("NaN bead mass", _nested("chain.mass", float("nan")), "chain[0].mass"),
    ("infinite bead mass", _nested("chain.mass", float("inf")), "chain[0].mass"),
    ("NaN drop height", scene_data(striker={"material": "al2o3", "mass": 1e-3,
                                            "drop_height": float("nan")}), "drop_height"),
    ("NaN gravity", scene_data(gravity=float("nan")), "gravity"),
    ("infinite gravity", scene_data(gravity=float("inf")), "gravity"),
    ("NaN diameter", scene_data(bead_diameter=float("nan")), "bead_diameter"),
    ("NaN added force", scene_data(**WALL, added_force={"beads": [1], "force": float("nan")}),
     "added_force.force"),
    ("infinite added force", scene_data(**WALL, added_force={"beads": [1],
                                                             "force": float("inf")}),
     "added_force.force"),
    ("infinite velocity", _nested("striker.velocity", float("inf")), "striker.velocity"),
    ("NaN duration", _nested("run.duration", float("nan")), "run.duration"),
    ("infinite timestep", _nested("run.timestep", float("inf")), "run.timestep"),
    ("duplicate top key", yaml.safe_dump(BASE) + "run: {duration: 1.0e-3, timestep: 1.0e-8, "
     "output_interval: 1.0e-6}\n", "given twice"),
    ("duplicate sensor", yaml.safe_dump(scene_data(sensors=None)) + "sensors:\n  top: 1\n  top: 2\n",
     "given twice"),
    ("unknown chain material", _nested("chain.material", "gold"), "chain[0].material"),
    ("unknown striker material", _nested("striker.material", "gold"), "striker.material"),
    ("unknown wall material", scene_data(wall={"material": "gold"}), "wall.material"),
    ("sensor beyond the chain", scene_data(sensors={"top": 9}), "sensors.top"),
    ("added force bead beyond the chain", scene_data(**WALL, added_force={"beads": [7],
                                                                          "force": 1.0}),
     "added_force.beads[0]"),
    ("added force pulling up", scene_data(**WALL, added_force={"beads": [1], "force": -50.0}),
     "added_force.force"),
    ("drop height and velocity", _nested("striker.drop_height", 0.004), "striker"),
    ("neither drop height nor velocity", _nested("striker.velocity", None), "striker"),
    ("name differs from the file", scene_data(name="other"), "name"),
    ("output interval not a multiple of dt", _nested("run.timestep", 3e-8),
     "run.output_interval"),
    ("duration not a multiple of the output interval", _nested("run.duration", 1.5e-6 + 1e-4),
     "run.duration"),
    ("unknown figure", scene_data(figures=["wall_force"]), "figures[0]"),
    ("figure given twice", scene_data(figures=["wall_forces", "wall_forces"]), "figures"),
    ("figures not a list", scene_data(figures="wall_forces"), "figures"),
    ("YAML syntax error", "name: test_chain\nchain: [\n", "not valid YAML"),
    ("empty file", "", "(top level)"),
    ("a list, not a mapping", "- 1\n- 2\n", "(top level)"),
    ("huge chain", _nested("chain.count", 10**9), "run"),
    ("run of 1e12 steps", _nested("run.duration", 1.0e4), "run"),
    # unit slips (analysis.setup.plausibility, analysis.runner.checked_model): the key, the
    # value and the likely slip in the line
    ("diameter in mm written as m", scene_data(bead_diameter=4.76),
     ("bead_diameter: 4.76 m", "likely a length in mm written as m (4.76 for 0.00476)")),
    ("diameter converted to m twice", scene_data(bead_diameter=4.76e-6),
     ("bead_diameter: 4.76e-06 m", "converted from mm to m twice")),
    ("steel bead mass in grams", _nested("chain.mass", 0.45),
     ("chain[0].mass: 0.45 kg", "denser than any solid", "likely a mass in g written as kg")),
    ("PTFE bead mass in grams", scene_data(chain=[{"material": "ptfe", "count": 3, "mass": 0.123}]),
     ("chain[0].mass: 0.123 kg", "likely a mass in g written as kg (0.123 for 0.000123)")),
    ("bead masses converted twice make the timestep too long",
     scene_data(chain=[{"material": "steel316", "count": 3, "mass": 0.45e-6}],
                run={"duration": 1.0e-4, "timestep": 5.0e-8, "output_interval": 1.0e-6}),
     ("chain[0].mass: timestep 5e-08 s", "only because of its masses",
      "converted from g to kg twice", "only if the masses are meant, use --timestep")),
    ("velocity in mm/s", _nested("striker.velocity", 280.0),
     ("striker.velocity: 280 m/s", "likely a speed in mm/s written as m/s (280 for 0.28)")),
    ("drop height giving over 50 m/s", scene_data(striker={"material": "al2o3", "mass": 0.47e-3,
                                                          "drop_height": 399.0}),
     ("striker.drop_height: 399 m", "88.5 m/s", "likely a length in mm written as m")),
    ("output over 1 GB: a sample every step for 0.1 s",
     scene_data(run={"duration": 0.1, "timestep": 1.0e-8, "output_interval": 1.0e-8}),
     ("run.output_interval: run.duration 0.1 s sampled every run.output_interval 1e-08 s",
      "over the limit of 1 GB", "--max-output-gb")),
]


def _write(tmp_path, case):
    path = tmp_path / "test_chain.yaml"
    if isinstance(case, str):
        path.write_text(case)
    else:
        path.write_text(yaml.safe_dump(case))
    return path


def _one_line_error(capsys, words, path=None):
    """The one line on stderr, with words (a string, or a tuple of strings all in it)."""
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1, lines
    line = lines[0]
    assert line.startswith("error: ") and "; fix: " in line, line
    assert all(w in line for w in ((words,) if isinstance(words, str) else words)), line
    if path is not None:
        assert str(path) in line
    return line


@pytest.mark.parametrize("case,words", [c[1:] for c in SCENE_CASES],
                         ids=[c[0] for c in SCENE_CASES])
def test_bad_scene(tmp_path, capsys, case, words):
    path, out = _write(tmp_path, case), tmp_path / "out"
    assert cli.main(["simulate", str(path), "--out", str(out)]) == 2
    _one_line_error(capsys, words, path)
    assert not out.exists()


GOOD = SCENES / "uniform_steel_solitary.yaml"
CLI_CASES = [
    ("timestep 0", ["--timestep", "0"], "--timestep"),
    ("timestep negative", ["--timestep=-1e-8"], "--timestep"),
    ("timestep not a number", ["--timestep", "fast"], "--timestep"),
    ("unknown engine", ["--engine", "gromacs"], "--engine"),
    ("timestep NaN", ["--timestep", "nan"], "--timestep"),
    ("timestep infinite", ["--timestep", "inf"], "--timestep"),
    ("duration 0", ["--duration", "0"], "--duration"),
    ("duration NaN", ["--duration", "nan"], "--duration"),
    ("duration negative", ["--duration=-1"], "--duration"),
    # 0.1 s: 1 s would write over 1 GB, refused by the output guard before the hours are asked
    ("max hours exceeded", ["--duration", "0.1", "--max-hours", "1e-9"], "--max-hours"),
    ("output over 1 GB: a duration of 1 s at the paper's output interval", ["--duration", "1.0"],
     ("run.duration 1 s sampled every run.output_interval 5e-07 s", "GB, over the limit of 1 GB")),
    ("max output exceeded", ["--duration", "1e-3", "--max-output-gb", "1e-4"],
     ("run.output_interval:", "over the limit of 0.0001 GB", "--max-output-gb")),
]


@pytest.mark.parametrize("extra,words", [c[1:] for c in CLI_CASES], ids=[c[0] for c in CLI_CASES])
def test_bad_command_line(tmp_path, capsys, extra, words):
    out = tmp_path / "out"
    try:
        code = cli.main(["simulate", str(GOOD), "--out", str(out), *extra])
    except SystemExit as exit_:  # argparse's own refusals
        code = exit_.code
    assert code == 2
    _one_line_error(capsys, words)
    assert not out.exists()


def test_out_that_is_a_file(tmp_path, capsys):
    out = tmp_path / "out"
    out.write_text("precious")
    assert cli.main(["simulate", str(GOOD), "--out", str(out), "--duration", "1e-5"]) == 2
    _one_line_error(capsys, "is a file")
    assert out.read_text() == "precious"


def test_out_where_no_folder_can_be_made(capsys):
    """/proc passes os.access for root, but no folder can be made in it."""
    assert cli.main(["simulate", str(GOOD), "--out", "/proc/nope/out", "--duration", "1e-5"]) == 2
    _one_line_error(capsys, ("/proc/nope/out: --out: cannot create folders in /proc", "fix: "))
    assert not Path("/proc/nope").exists()


def test_non_utf8_scene(tmp_path, capsys):
    path = tmp_path / "test_chain.yaml"
    path.write_bytes(b"name: test\xff\n")
    assert cli.main(["simulate", str(path), "--out", str(tmp_path / "o")]) == 2
    _one_line_error(capsys, "UTF-8", path)


def test_missing_scene(tmp_path, capsys):
    assert cli.main(["simulate", str(tmp_path / "nope.yaml"), "--out", str(tmp_path / "o")]) == 2
    _one_line_error(capsys, "cannot read")


@pytest.mark.parametrize("target", ["nan", "-1", "1e9"])
def test_calibrate_with_a_target_it_cannot_reach(tmp_path, capsys, target):
    scene = tmp_path / "test_chain.yaml"
    scene.write_text(yaml.safe_dump(scene_data(**WALL, run={"duration": 2e-5, "timestep": 1e-8,
                                                            "output_interval": 1e-6})))
    assert cli.main(["calibrate", str(scene), "--target-wall-peak", target]) == 2
    _one_line_error(capsys, "--target-wall-peak")


@pytest.mark.parametrize("nu", [-1.0, 0.5, 0.7, float("nan")])
def test_materials_outside_the_elastic_range(tmp_path, nu):
    materials = tmp_path / "materials.yaml"
    good = yaml.safe_load((SCENES.parent / "materials.yaml").read_text())
    good["steel316"]["poisson_ratio"] = nu
    materials.write_text(yaml.safe_dump(good))
    scene = tmp_path / "test_chain.yaml"
    scene.write_text(yaml.safe_dump(BASE))
    with pytest.raises(InputError, match="steel316.poisson_ratio"):
        scenes.load(scene, materials)


def test_the_catalogue_has_at_least_sixty_cases():
    assert len(SCENE_CASES) + len(CLI_CASES) + 4 + 3 + 4 >= 60


# Raise sites that a user cannot reach through the CLI, each with why (argparse's choices
# guard the engine name; the step names are the CLI's own; DuplicateKey is caught by
# schema.read_yaml and becomes an InputError; compare's check guards the pipeline's own files;
# the package's __getattr__ (for analysis.__version__) answers other names as Python expects;
# batch.simulate's checks guard its caller's own list of models, which no CLI command builds yet).
INTERNAL_RAISES = {("analysis/__init__.py", "AttributeError"),
                   ("analysis/runner.py", "ValueError"),
                   ("analysis/plots/captions.py", "ValueError"),
                   ("analysis/paper/claims.py", "ValueError"),  # a claim pointing at a paper value it lacks
                   ("analysis/pipeline/dependencies.py", "KeyError"),
                   ("analysis/setup/schema.py", "DuplicateKey"),
                   ("analysis/measure/compare.py", "ValueError"),
                   ("analysis/engines/batch.py", "ValueError"),
                   ("analysis/engines/lammps/render.py", "ValueError")}  # extras it does not know
# argparse.ArgumentTypeError: argparse hands it to cli._Parser.error, which prints one line
# (test_cli.test_new_run_options_refuse_misuse_in_one_line checks --timestep banana).
USER_FACING = {"InputError", "EngineError", "RunError", "KeyboardInterrupt",
               "argparse.ArgumentTypeError"}


def test_every_raise_site_is_a_one_line_error_or_internal():
    """Walks every raise in analysis/: it raises one of the errors the CLI turns into one line
    (or re-raises), or it is a listed internal site."""
    import ast

    from analysis.paths import REPO
    found = set()
    for path in (REPO / "analysis").rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Raise) and node.exc is not None:
                call = node.exc.func if isinstance(node.exc, ast.Call) else node.exc
                name = call.id if isinstance(call, ast.Name) else ast.unparse(call)
                if name not in USER_FACING:
                    found.add((str(path.relative_to(REPO)), name))
    assert found == INTERNAL_RAISES
