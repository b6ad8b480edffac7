"""The LAMMPS that runs: which command, what it is, and what input syntax it accepts.

Which command (``chosen``), first given wins:

    flag     ``--lmp CMD`` on the command line (``use``)
    env      the environment variable GRANULAR_CONTAINERS_LMP
    config   the pipeline configuration's ``lammps: {command: CMD}`` (inputs/pipeline.yaml;
             the rule files pass it to the steps as ``--lmp-config CMD``, ``use``)
    default  the ``lmp`` of this environment's lammps wheel (its binary, run with the MPICH
             library path its launcher script would set: ``wheel_lmp``)

CMD is a command line, split as a POSIX shell would (shlex), so it may carry a launcher and
options: ``mpirun -np 4 /opt/lammps/bin/lmp -sf omp``. The run appends ``-in ... -log ...``
to it. Its MPI ranks are then the line's own: the ``ranks`` option of run.command (the
wheel's mpiexec) applies to the wheel's lmp only.

What it is (``current``): its ``-h`` output, read once per command in a process: the version
(``LAMMPS (29 Sep 2021 - Update 2)``, ``... Simulator - 22 Jul 2025 - Update 4``) and the
installed packages. A command that is not found, does not start, is not LAMMPS, is older
than OLDEST or lacks GRANULAR is refused in one line naming it (InputError: exit status 2).

What it accepts (``syntax``): the template's version-dependent keywords, each decided from
the version's date alone, here and nowhere else.
"""

import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
from dataclasses import dataclass, field
from datetime import date, datetime
from functools import cache
from pathlib import Path

from analysis import paths
from analysis.errors import EngineError, InputError

VARIABLE = paths.LMP_VARIABLE         # the environment variable naming the LAMMPS command
CONFIG_KEY = "lammps.command"         # the pipeline configuration's key for it
CONFIG_FILE = "inputs/pipeline.yaml"  # the configuration the Snakefile reads

# The oldest LAMMPS the rendered inputs run on: every keyword they use exists from 14 May 2021
# (limit_damping, lammps/lammps#2698, the newest of them), but fix wall/gran's damping with
# the granular style was wrong in that release (lammps/lammps#2812, fixed in July 2021);
# 29 Sep 2021 (stable, Debian bookworm's) is the oldest version checked here.
OLDEST = date(2021, 9, 29)
# compute reduce's `inputs local` keyword (lammps/lammps#3896, released 21 Nov 2023): from
# then on a local input (compute pair/local) must be declared with it; before, compute reduce
# told per-atom from local inputs itself and rejected the keyword ("Illegal compute reduce
# command"). The same reduction either way.
REDUCE_INPUTS_KEYWORD = date(2023, 11, 21)
PACKAGES = ("GRANULAR",)  # what the inputs need: pair_style granular, fix wall/gran
HELP_TIMEOUT_S = 60.0     # a launcher (mpirun, srun) may take a while to start


def syntax(released: date | None = None) -> dict[str, bool]:
    """The template's version-dependent choices for a LAMMPS released on that date (None:
    the newest syntax, the wheel's)."""
    released = released or date.max
    return {"reduce_inputs_local": released >= REDUCE_INPUTS_KEYWORD}


def program(name: str, fix: str) -> str:
    """name beside the Python interpreter (this environment's wheels), else on PATH."""
    beside = Path(sys.executable).parent / name
    found = str(beside) if beside.exists() else shutil.which(name)
    if not found:
        raise EngineError(f"'{name}' not found beside the Python interpreter or on PATH; "
                          f"fix: {fix}")
    return found


def _wheel_binary(script: str) -> tuple[str, dict[str, str]] | None:
    """The wheel's lmp binary and its environment, when script is the wheel's bin/lmp.

    That script is Python that runs lammps/lmp with subprocess.call after adding MPICH's
    library folder to LD_LIBRARY_PATH (lammps.executable): a parent-death signal (run.py's
    _dies_with) would end the script and leave the binary running, orphaned. So the binary
    runs directly, with the same environment; with LAMMPS plugins installed (the script also
    sets their path), None: the script runs."""
    from importlib import metadata
    try:
        with open(script, "rb") as f:
            if b"lammps.executable" not in f.read(4096):
                return None
        if list(metadata.entry_points(group="lammps.plugins")):
            return None
        binary = next(p.locate() for p in metadata.files("lammps") or ()
                      if str(p) == "lammps/lmp")
        mpi = [p.locate().parent for p in metadata.files("mpich") or ()
               if "libmpi.so" in str(p)]
    except (OSError, StopIteration, metadata.PackageNotFoundError):
        return None
    if not Path(binary).is_file():
        return None
    env = dict(os.environ)
    if mpi:
        env["LD_LIBRARY_PATH"] = os.pathsep.join(
            [v for v in (env.get("LD_LIBRARY_PATH"), str(mpi[0])) if v])
    return str(binary), env


def wheel_lmp() -> tuple[str, dict[str, str] | None]:
    """The lmp of this environment's lammps wheel (its binary) and its environment, else lmp
    on PATH with the driver's environment (None)."""
    found = program("lmp", "run 'make test' to build .venv/ with lammps[mpi]")
    return _wheel_binary(found) or (found, None)


@dataclass(frozen=True)
class Choice:
    """The LAMMPS command chosen, before it is run: its words, where it came from (source:
    flag, env, config or default; where and key: how a one-line error names it, the option,
    variable or file, then the command, as in ``GRANULAR_CONTAINERS_LMP: /usr/bin/true: not
    LAMMPS: ...; fix: ...``) and the environment it runs in (None: the driver's)."""

    words: tuple[str, ...]
    source: str
    where: str
    key: str
    env: dict | None = field(default=None, compare=False, hash=False, repr=False)

    @property
    def text(self) -> str:
        return shlex.join(self.words)


_selected: dict[str, str | None] = {"flag": None, "config": None}


def use(flag: str | None = None, config: str | None = None) -> None:
    """The process's --lmp command and the pipeline configuration's (None: not given); the
    command line calls this before a command that runs LAMMPS."""
    _selected.update(flag=flag, config=config)


def chosen() -> Choice:
    """The command that runs LAMMPS in this process, by the precedence of the module
    docstring, located (its first word found) but not yet run. An empty environment variable
    counts as unset."""
    given = [("flag", "--lmp", _selected["flag"]),
             ("env", VARIABLE, os.environ.get(VARIABLE) or None),
             ("config", CONFIG_FILE, _selected["config"])]
    for source, where, line in given:
        if line is not None:
            key = f"{CONFIG_KEY}: {line}" if source == "config" else line
            return _located(source, where, key, line)
    binary, env = wheel_lmp()
    return Choice((binary,), "default", "the lammps wheel", binary, env)


def _located(source: str, where: str, key: str, line: str) -> Choice:
    """A user's command line as a Choice, once its first word is found (an executable file,
    or a program on PATH)."""
    fix = ("give a LAMMPS executable (a path, or a program on PATH), optionally after its "
           "launcher: e.g. 'mpirun -np 4 lmp'")
    try:
        words = tuple(shlex.split(line))
    except ValueError as exc:
        raise InputError(where, key, f"not a command line: {exc}", fix) from None
    if not words:
        raise InputError(where, key, "the command is empty", fix)
    found = shutil.which(words[0])
    if found is None:
        raise InputError(where, key, f"{words[0]!r} is not an executable file nor a program "
                         "on PATH", fix)
    if os.sep in words[0]:  # a path: absolute, since LAMMPS runs in its work folder
        words = (os.path.abspath(found), *words[1:])
    return Choice(words, source, where, key)


@dataclass(frozen=True)
class Version:
    """What `lmp -h` says of an executable: its version as printed, the release date it
    starts with, and its installed packages."""

    text: str                  # "29 Sep 2021 - Update 2"
    released: date
    packages: tuple[str, ...]


VERSION_LINE = re.compile(
    r"(?:LAMMPS \(|Massively Parallel Simulator - )"
    r"(?P<date>\d{1,2} [A-Z][a-z]{2} \d{4})(?P<rest>(?: - [^\n)]*)?)")
# The packages section of -h: "Installed packages:", a blank line, the names, a blank line.
PACKAGES_SECTION = re.compile(r"^Installed packages:\s*\n\s*\n(?P<names>(?:.+\n?)+)", re.M)


def parse_help(text: str) -> Version | None:
    """The version and the installed packages in LAMMPS' -h output; None if it has no LAMMPS
    version line (not LAMMPS)."""
    found = VERSION_LINE.search(text)
    if found is None:
        return None
    try:
        released = datetime.strptime(found["date"], "%d %b %Y").date()
    except ValueError:
        return None
    section = PACKAGES_SECTION.search(text)
    packages = tuple(section["names"].split()) if section else ()
    return Version(found["date"] + found["rest"].rstrip(), released, packages)


@dataclass(frozen=True)
class Installation:
    """A LAMMPS command that can run the project's inputs: the choice, what its -h says, the
    path of its LAMMPS executable and the syntax the template emits for it."""

    choice: Choice
    version: Version
    path: str      # the resolved path of the LAMMPS executable in the command line
    launcher: str | None  # the resolved path of the line's first word, if that is not LAMMPS

    @property
    def syntax(self) -> dict[str, bool]:
        return syntax(self.version.released)

    def record(self) -> dict:
        """What the provenance says of the LAMMPS that ran."""
        found = {"command": self.choice.text, "path": self.path,
                 "version": self.version.text, "source": self.choice.source}
        if self.launcher is not None:
            found["launcher"] = self.launcher
        return found


@cache
def _help_text(words: tuple[str, ...], env: tuple | None) -> tuple[int, str]:
    """The exit status and the output (stdout, then stderr) of the command with -h, in the
    environment given (its items; None: the driver's): run once per command and process."""
    # its own session, ended whole on a timeout: a launcher's ranks must not outlive it
    proc = subprocess.Popen([*words, "-h"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            stdin=subprocess.DEVNULL, text=True, errors="replace",
                            env=None if env is None else dict(env), start_new_session=True)
    try:
        out, err = proc.communicate(timeout=HELP_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        raise
    return proc.returncode, out + err


def _executable(words: tuple[str, ...]) -> tuple[str, str | None]:
    """(resolved path of the LAMMPS executable, of the launcher before it or None): the last
    word whose name starts with lmp or lammps (case aside), else the first word."""
    def resolved(word: str) -> str:
        return os.path.realpath(shutil.which(word) or word)
    named = [i for i, w in enumerate(words) if Path(w).name.lower().startswith(("lmp", "lammps"))]
    at = named[-1] if named else 0
    return resolved(words[at]), (resolved(words[0]) if at > 0 else None)


def describe(choice: Choice) -> Installation:
    """The choice's Installation (module docstring), from one run of its -h."""
    fix = (f"give a LAMMPS executable of {OLDEST:%d %b %Y} or later with the "
           f"{', '.join(PACKAGES)} package (--lmp, {VARIABLE}, or {CONFIG_KEY} in "
           f"{CONFIG_FILE}), or none of them for the wheel's")
    where, key = choice.where, choice.key
    try:
        status, text = _help_text(choice.words, None if choice.env is None
                                  else tuple(sorted(choice.env.items())))
    except subprocess.TimeoutExpired:
        raise InputError(where, key, f"its -h did not finish within {HELP_TIMEOUT_S:g} s",
                         fix) from None
    except OSError as exc:
        raise InputError(where, key, f"cannot be started: {exc.strerror}", fix) from None
    version = parse_help(text)
    if version is None:
        last = (text.strip().splitlines() or ["(no output)"])[-1].strip()
        raise InputError(where, key, f"not LAMMPS: its -h printed no LAMMPS version line "
                         f"(exit {status}; last line: {last[:120]!r})", fix)
    if version.released < OLDEST:
        raise InputError(where, key, f"LAMMPS {version.text} is older than "
                         f"{OLDEST:%d %b %Y}, the oldest the rendered inputs run on", fix)
    missing = [p for p in PACKAGES if p not in version.packages]
    if missing:
        raise InputError(where, key, f"LAMMPS {version.text} lacks the {', '.join(missing)} "
                         "package (pair_style granular, fix wall/gran)", fix)
    return Installation(choice, version, *_executable(choice.words))


def current() -> Installation:
    """The LAMMPS this process runs (chosen, then described: its -h read once per command)."""
    return describe(chosen())
