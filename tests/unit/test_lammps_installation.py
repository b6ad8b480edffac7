"""Which LAMMPS runs, without running one: `lmp -h` parsed from real captured outputs (Debian
bookworm's 29 Sep 2021 stable and the wheel's 22 Jul 2025), the precedence of --lmp,
GRANULAR_CONTAINERS_LMP, the pipeline configuration and the wheel, the one-line refusals, the
version-gated syntax of the rendered input and the provenance record (the runs on Debian's
LAMMPS are tests/integration/test_lammps_system.py)."""

import os
import shlex
import sys
from datetime import date
from pathlib import Path

import pytest

from analysis import cli, paths, provenance
from analysis.engines.lammps import installation, render, run
from analysis.errors import EngineError, InputError
from analysis.model import chain
from analysis.paths import REPO
from analysis.setup import scenes

HELP = Path(__file__).parents[1] / "lmp_help"  # tests/lmp_help/: `lmp -h` outputs, captured
DEBIAN = (HELP / "debian_29Sep2021.txt").read_text()  # /usr/bin/lmp of apt's lammps
WHEEL = (HELP / "wheel_22Jul2025.txt").read_text()    # the lammps[mpi] wheel's lmp
PROGRAM = shlex.quote(sys.executable)  # a command that exists (never run here: -h is faked)


@pytest.fixture(autouse=True)
def nothing_chosen(monkeypatch):
    """Each test starts with no --lmp, no configuration and no environment variable, and
    no -h output remembered from another test."""
    monkeypatch.setattr(installation, "_selected", {"flag": None, "config": None})
    monkeypatch.delenv(installation.VARIABLE, raising=False)


def helps(monkeypatch, text: str, status: int = 0) -> None:
    """Every command's -h prints text (no process is started)."""
    monkeypatch.setattr(installation, "_help_text", lambda words, env: (status, text))


def test_help_of_both_versions_gives_version_date_and_packages():
    debian, wheel = installation.parse_help(DEBIAN), installation.parse_help(WHEEL)
    assert debian.released == date(2021, 9, 29) and debian.text.startswith("29 Sep 2021")
    assert wheel.released == date(2025, 7, 22) and wheel.text == "22 Jul 2025 - Update 4"
    for version in (debian, wheel):
        assert "GRANULAR" in version.packages and "KSPACE" in version.packages
        assert all(p.upper() == p for p in version.packages)  # names only, no prose


def test_help_of_another_program_is_not_lammps():
    assert installation.parse_help("") is None
    assert installation.parse_help("usage: true [--help]\n") is None


def test_the_syntax_follows_the_release_date_alone():
    """compute reduce's `inputs local` from 21 Nov 2023 on, none before; the newest by default."""
    assert not installation.syntax(date(2023, 11, 20))["reduce_inputs_local"]
    assert installation.syntax(date(2023, 11, 21))["reduce_inputs_local"]
    assert installation.syntax()["reduce_inputs_local"]
    assert not installation.syntax(installation.parse_help(DEBIAN).released)["reduce_inputs_local"]
    assert installation.syntax(installation.parse_help(WHEEL).released)["reduce_inputs_local"]


def test_the_rendered_input_differs_only_where_the_versions_do(tmp_path):
    model = chain.build(scenes.load(REPO / "inputs/scenes/double_container_solitary.yaml"))
    old = render.render(model, tmp_path / "old", syntax=installation.syntax(date(2021, 9, 29)))
    new = render.render(model, tmp_path / "new", syntax=installation.syntax(date(2025, 7, 22)))
    old_lines, new_lines = old.read_text().splitlines(), new.read_text().splitlines()
    changed = sorted(set(old_lines) ^ set(new_lines))
    assert [ln for ln in changed if not ln.startswith("#")] == [
        "compute         contact_force_max all reduce max c_contact_force",
        "compute         contact_force_max all reduce max c_contact_force inputs local"]


def test_precedence_flag_then_environment_then_configuration_then_the_wheel(monkeypatch):
    flag, env, config = (f"{PROGRAM} -c {n}" for n in ("flag", "env", "config"))
    installation.use(flag, config)
    monkeypatch.setenv(installation.VARIABLE, env)
    assert (installation.chosen().text, installation.chosen().source) == (flag, "flag")
    installation.use(None, config)
    assert (installation.chosen().text, installation.chosen().source) == (env, "env")
    monkeypatch.setenv(installation.VARIABLE, "")  # set but empty: unset, as shells mean it
    assert (installation.chosen().text, installation.chosen().source) == (config, "config")
    installation.use(None, None)
    default = installation.chosen()
    assert default.source == "default" and default.words == (run.executable(),)


def test_a_launcher_line_is_split_as_a_shell_would_and_run_as_given(monkeypatch):
    line = f"{PROGRAM} -np 4 '/opt/my lammps/lmp_mpi' -sf omp"
    installation.use(line)
    assert installation.chosen().words == (sys.executable, "-np", "4", "/opt/my lammps/lmp_mpi",
                                           "-sf", "omp")
    assert run.command(1)[:6] == list(installation.chosen().words)
    assert run.command(1)[6:] == ["-in", paths.LAMMPS_INPUT, "-log", paths.LAMMPS_LOG,
                                  "-screen", "none", "-nocite"]
    # the line's launcher gives the ranks: the wheel's mpiexec is not put before it
    with pytest.raises(EngineError, match=r"ranks=2 .*'mpirun -np 2 lmp'"):
        run.command(2)


def one_line(error: InputError, where: str, *words: str) -> None:
    text = str(error)
    assert "\n" not in text and text.startswith(f"{where}: ") and "; fix: " in text
    for word in words:
        assert word in text, text


@pytest.mark.parametrize("line,problem", [("/nonexistent/lmp", "not an executable file"),
                                          ("lmp 'unbalanced", "not a command line"),
                                          ("   ", "empty")])
def test_a_command_that_cannot_be_found_is_refused_in_one_line(line, problem):
    installation.use(line)
    with pytest.raises(InputError) as refused:
        installation.chosen()
    one_line(refused.value, "--lmp", problem)


@pytest.mark.parametrize("text,problem", [
    ("usage: frobnicate [-h]\n", "not LAMMPS"),
    (DEBIAN.replace("29 Sep 2021", "3 Mar 2020"), "LAMMPS 3 Mar 2020 - Update 2 is older than 29 Sep 2021"),
    (DEBIAN.replace(" GRANULAR ", " ").replace("\nGRANULAR ", "\n"), "lacks the GRANULAR package"),
])
def test_a_command_that_cannot_run_the_inputs_is_refused_naming_it(monkeypatch, text, problem):
    helps(monkeypatch, text)
    monkeypatch.setenv(installation.VARIABLE, f"{PROGRAM} -c pass")
    with pytest.raises(InputError) as refused:
        installation.current()
    one_line(refused.value, installation.VARIABLE, problem, sys.executable)


def test_the_configuration_is_named_by_its_file_and_key(monkeypatch):
    helps(monkeypatch, "no version here\n")
    installation.use(None, f"{PROGRAM} -c pass")
    with pytest.raises(InputError) as refused:
        installation.current()
    one_line(refused.value, installation.CONFIG_FILE, installation.CONFIG_KEY, "not LAMMPS",
             sys.executable)


def test_simulate_refuses_a_bad_lmp_with_exit_2_and_one_line(tmp_path, capsys):
    scene = paths.scene_file("uniform_steel_solitary")
    status = cli.main(["simulate", str(scene), "--engine", "lammps", "--lmp", "/nonexistent/lmp",
                       "--out", str(tmp_path / "out")])
    error = capsys.readouterr().err
    assert status == 2 and error.count("\n") == 1 and error.startswith("error: --lmp: ")
    assert not (tmp_path / "out").exists()


def test_the_record_names_command_path_version_and_source(monkeypatch, tmp_path):
    helps(monkeypatch, DEBIAN)
    lmp = tmp_path / "lmp_mpi"
    line = f"{PROGRAM} -np 2 {shlex.quote(str(lmp))}"  # a launcher, then a word naming lmp
    monkeypatch.setenv(installation.VARIABLE, line)
    record = installation.current().record()
    assert record == {"command": line, "path": os.path.realpath(lmp),
                      "version": installation.parse_help(DEBIAN).text, "source": "env",
                      "launcher": os.path.realpath(sys.executable)}
    assert provenance.record(lammps=record)["lammps"] == record
    assert "lammps" not in provenance.record()  # a reference run's provenance names none


def test_a_relative_path_is_made_absolute_since_lammps_runs_in_its_work_folder(tmp_path,
                                                                                monkeypatch):
    program = tmp_path / "bin" / "lmp"
    program.parent.mkdir()
    program.write_text("#!/bin/sh\n")
    program.chmod(0o755)
    monkeypatch.chdir(tmp_path)
    installation.use(flag="bin/lmp -sf omp")
    choice = installation.chosen()
    assert choice.words == (str(program), "-sf", "omp") and choice.key == "bin/lmp -sf omp"
    installation.use(flag="sh -c true")  # a program on PATH stays a name
    assert installation.chosen().words[0] == "sh"
