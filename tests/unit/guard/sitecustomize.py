"""The unit tier's guard: no process of a unit test starts LAMMPS (lmp, or mpiexec for it) or
Snakemake. tests/unit/conftest.py loads this file into the test process, and puts its folder
first on PYTHONPATH, so that every Python process a unit test starts imports it as its
sitecustomize module and is guarded too. A refused start raises TierError and is written to
the file named by UNIT_TIER_REFUSED, so that the test fails even where the code under test
catches the error (a child process can only report through that file)."""

import os
import subprocess

REFUSED_FILE = "UNIT_TIER_REFUSED"
PROGRAMS = {"lmp", "mpiexec", "mpirun", "snakemake"}


class TierError(RuntimeError):
    pass


def refused_command(args, executable=None) -> str | None:
    """The command line if it starts one of PROGRAMS (or `python -m snakemake`), else None."""
    if isinstance(args, (str, bytes, os.PathLike)):
        words = os.fsdecode(args).split()  # a shell command: any word may start a program
        starts = words
    else:
        words = [os.fsdecode(a) for a in args]
        starts = words[:1] + ([os.fsdecode(executable)] if executable else [])
    modules = [b for a, b in zip(words, words[1:], strict=False) if a == "-m"]
    if {os.path.basename(w) for w in starts} & PROGRAMS or "snakemake" in modules:
        return " ".join(words)
    return None


def guarded(execute_child, report):
    """subprocess.Popen._execute_child that reports and refuses what refused_command names."""
    def execute(self, args, executable, *rest):
        command = refused_command(args, executable)
        if command is not None:
            report(command)
            raise TierError(f"a unit test started {command!r}: tests/unit/ runs no LAMMPS and "
                            "no Snakemake; move the test to tests/integration/")
        return execute_child(self, args, executable, *rest)
    return execute


def _to_file(command: str) -> None:
    with open(os.environ[REFUSED_FILE], "a", encoding="utf-8") as refused:
        refused.write(command + "\n")


if __name__ == "sitecustomize" and os.environ.get(REFUSED_FILE):
    subprocess.Popen._execute_child = guarded(subprocess.Popen._execute_child, _to_file)
