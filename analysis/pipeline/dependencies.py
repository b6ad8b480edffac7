"""The code each pipeline step reaches, read from the source: a rule's code inputs.

A step is a function of analysis.pipeline.steps, run through ``python -m analysis``. Its code
is what that process can execute:

- the entry point (analysis/__main__.py, cli.py) and what they import at module level;
- the step's function, and every function it reaches, followed name by name through the
  modules whose functions import what they use in their own bodies (``BY_FUNCTION``: cli,
  the steps, the run layer and the warm interpreter). A name in a function means what it is
  bound to there: a parameter or local variable is nothing, a local import is that import,
  else the module's own function of that name or its module-level import. So a local variable ``ensembles``
  or a module imported as ``design`` is never taken for the step of that name;
- every other project module reached, whole: its imports anywhere in its file (function-level
  ones included, so the closure errs on the side of rerunning), with the packages that hold
  them, and the data files it reads (``DATA``).

Editing any file of the closure reruns the step; a module outside it is never imported by
the step (the pipeline tests check this on a real run).
"""

import ast
import json
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from analysis import paths
from analysis.files import write_json

PACKAGE = "analysis"
STEPS = "analysis.pipeline.steps"
ENTRY = ("analysis.__main__", "analysis.cli")
# Modules whose functions import what they use in their bodies: followed function by function
# (the warm interpreter's client, which __main__ imports, reaches no project module; its
# server's preload does not run in a step).
BY_FUNCTION = frozenset({"analysis.cli", STEPS, "analysis.runner", "analysis.warm"})

# Files a module reads as part of its logic: editing one is editing the code.
DATA = {
    "analysis.setup.schema": sorted(paths.SCHEMAS.glob("*.json")),
    "analysis.setup.materials": [paths.MATERIALS],
    "analysis.engines.lammps.render": [paths.TEMPLATES / "chain.lmp.j2",
                                       paths.TEMPLATES / "chain.data.j2",
                                       *sorted((paths.TEMPLATES / "effects").glob("*.lmp.j2"))],
    "analysis.report.document": sorted(paths.TEMPLATES.glob("report*.j2")),
    "analysis.captions": sorted(paths.CAPTIONS.glob("*.rst")),
    "analysis.plots.captions": sorted((paths.CAPTIONS / "scene").glob("*.rst")),
    "analysis.measure.auto_timestep": [paths.ERROR_MODEL],
}


def module_file(module: str) -> Path:
    base = paths.REPO.joinpath(*module.split("."))
    return base / "__init__.py" if base.is_dir() else base.with_suffix(".py")


def _is_module(name: str) -> bool:
    base = paths.REPO.joinpath(*name.split("."))
    return base.is_dir() or base.with_suffix(".py").exists()


def _with_packages(module: str) -> set[str]:
    parts = module.split(".")
    return {".".join(parts[:i]) for i in range(1, len(parts) + 1)}


@cache
def _tree(module: str) -> ast.Module:
    return ast.parse(module_file(module).read_text(), filename=str(module_file(module)))


@dataclass(frozen=True)
class Reads:
    """What a piece of code (a statement, a function, a module) imports and reads, from one
    walk of its syntax tree."""

    bindings: dict  # local name -> (project module, attribute or None), by its imports
    imported: frozenset  # the project modules its imports import
    names: frozenset  # the names it reads
    attributes: frozenset  # the (name, attribute) pairs it reads
    bound: frozenset  # the names it binds other than by import (parameters, assignments, ...)

    def __or__(self, other: "Reads") -> "Reads":
        return Reads({**self.bindings, **other.bindings}, self.imported | other.imported,
                     self.names | other.names, self.attributes | other.attributes,
                     self.bound | other.bound)


NOTHING = Reads({}, frozenset(), frozenset(), frozenset(), frozenset())


def _reads(top: ast.AST) -> Reads:
    bindings, imported, names, attributes, bound = {}, set(), set(), set(), set()
    for node in ast.walk(top):
        if isinstance(node, ast.Name):
            (names if isinstance(node.ctx, ast.Load) else bound).add(node.id)
        elif isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name):
            attributes.add((node.value.id, node.attr))
        elif isinstance(node, ast.arg):
            bound.add(node.arg)
        elif isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef) \
                and node is not top:
            bound.add(node.name)
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name.split(".")[0] == PACKAGE:
                    imported.add(a.name)
                    # `import analysis.x.y` binds analysis; `import analysis.x.y as z` binds z
                    bindings[a.asname or PACKAGE] = (a.name if a.asname else PACKAGE, None)
        elif isinstance(node, ast.ImportFrom) and node.module and \
                node.module.split(".")[0] == PACKAGE:
            for a in node.names:
                sub = f"{node.module}.{a.name}"
                target = (sub, None) if _is_module(sub) else (node.module, a.name)
                bindings[a.asname or a.name] = target
                imported.add(target[0])
    return Reads(bindings, frozenset(imported), frozenset(names), frozenset(attributes),
                 frozenset(bound - bindings.keys()))


DEFINITIONS = ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef


@cache
def _module(module: str) -> tuple[Reads, dict[str, Reads]]:
    """What a module's own statements read (all but its definitions' bodies: what importing
    it runs), and what each of its top-level functions and classes reads."""
    body, definitions = NOTHING, {}
    for node in _tree(module).body:
        if isinstance(node, DEFINITIONS):
            definitions[node.name] = _reads(node)
        else:
            body = body | _reads(node)
    return body, definitions


def _targets(bindings: dict, names, attributes):
    """What the names read resolve to through these import bindings: modules, and functions
    of BY_FUNCTION modules as (module, name)."""
    modules, functions = set(), set()
    for name in names & bindings.keys():
        module, attribute = bindings[name]
        modules.add(module)
        if attribute is not None and module in BY_FUNCTION:
            functions.add((module, attribute))
    for name, attribute in attributes:
        if name in bindings and bindings[name][1] is None and bindings[name][0] in BY_FUNCTION:
            functions.add((bindings[name][0], attribute))
    return modules, functions


@cache
def _reached_by_function(module: str, name: str) -> tuple[set[str], set[tuple[str, str]]]:
    """The modules one function of a BY_FUNCTION module imports, and the functions it reaches
    directly: in its own module, or in other BY_FUNCTION modules. A name the function binds
    itself (a parameter, a local variable) is nothing; one it imports is that import; any
    other is the module's own function of that name or its module-level import."""
    body, definitions = _module(module)
    if name not in definitions:  # a constant: the module itself
        return {module}, set()
    own = definitions[name]
    modules, functions = _targets(own.bindings, own.names, own.attributes)
    hidden = own.bindings.keys() | own.bound
    rest = own.names - hidden
    more_modules, more_functions = _targets(
        body.bindings, rest, {(n, a) for n, a in own.attributes if n not in hidden})
    functions |= more_functions | {(module, n) for n in rest & definitions.keys()}
    return modules | more_modules | own.imported | {module}, functions


@cache
def _reached_on_import(module: str) -> tuple[set[str], set[tuple[str, str]]]:
    """What importing a module runs: a BY_FUNCTION module's module-level statements, or a
    whole module (its imports anywhere in the file, and the functions of BY_FUNCTION
    modules it reads). The entry point's call of cli.main, which dispatches to the step, is
    not followed: the closure starts from the step itself."""
    body, definitions = _module(module)
    if module in ENTRY:
        return set(body.imported), set()
    reads = body
    if module not in BY_FUNCTION:
        for part in definitions.values():
            reads = reads | part
    modules, functions = _targets(reads.bindings, reads.names, reads.attributes)
    return modules | reads.imported, functions


def closure(modules, functions=()) -> set[str]:
    """The modules (with their packages) and everything they import, and the functions given
    ((module, name) of BY_FUNCTION modules) with everything they reach, transitively."""
    todo_modules = set().union(*(_with_packages(m) for m in modules), set())
    todo_functions = set(functions)
    done_modules: set[str] = set()
    done_functions: set[tuple[str, str]] = set()
    while todo_modules or todo_functions:
        if todo_functions:
            item = todo_functions.pop()
            done_functions.add(item)
            found, more = _reached_by_function(*item)
        else:
            module = todo_modules.pop()
            done_modules.add(module)
            found, more = _reached_on_import(module)
        todo_modules |= set().union(set(), *(_with_packages(m) for m in found)) - done_modules
        todo_functions |= more - done_functions
    return done_modules


@cache
def step_modules(step: str) -> frozenset[str]:
    """Every project module the step may import (module docstring)."""
    steps = _module(STEPS)[1]
    if step not in steps:
        raise KeyError(f"no step {step!r} in {STEPS}; steps: {', '.join(sorted(steps))}")
    return frozenset(closure(ENTRY, [(STEPS, step)]))


def _files(modules) -> list[str]:
    files = {module_file(m) for m in modules} | {f for m in modules for f in DATA.get(m, [])}
    return sorted(str(Path(f).relative_to(paths.REPO)) for f in files)


def module_files(modules) -> list[str]:
    """The files of these modules and of everything they import, relative to the repository:
    the code inputs of a rule that runs a script outside the steps (e.g. a benchmark); kept
    in CACHE like step_files."""
    key = "modules " + " ".join(sorted(modules))
    return _remembered(key, lambda: _files(closure(set(modules))))


def _stamps() -> list:
    """(path, mtime, size) of every file the closures are read from (the package's sources
    and the data files of DATA, as listed now): the key of the cache below."""
    files = sorted({*paths.PACKAGE.rglob("*.py"), *(f for fs in DATA.values() for f in fs)})
    return [(str(f), f.stat().st_mtime_ns, f.stat().st_size) for f in files]


CACHE = paths.REPO / ".snakemake" / "code_inputs.json"  # beside Snakemake's own metadata


@cache
def _cached() -> dict:
    """The code inputs (step_files, module_files) of an earlier read, if no source or data
    file has changed since (a dry run on a finished pipeline then parses no source); an
    empty record otherwise."""
    stamps = _stamps()
    try:
        record = json.loads(CACHE.read_text())
    except (OSError, ValueError):
        record = {}
    same = record.get("stamps") == json.loads(json.dumps(stamps)) and "files" in record
    return record if same else {"stamps": stamps, "files": {}}


def _remembered(key: str, files) -> list[str]:
    """files() (a sorted list of paths), kept in CACHE under key while the sources are
    unchanged."""
    record = _cached()
    if key not in record["files"]:
        record["files"][key] = files()
        try:
            write_json(CACHE, record)
        except OSError:  # a read-only checkout: the cache is only a saving
            pass
    return record["files"][key]


def step_files(step: str) -> list[str]:
    """The step's code inputs: its modules' files and the data files they read, relative to
    the repository, sorted (kept in CACHE while the sources are unchanged)."""
    return _remembered(step, lambda: _files(step_modules(step)))
