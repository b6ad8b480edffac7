"""The code each pipeline step depends on, read from the imports: a rule's code inputs.

A step is a function of analysis.pipeline.steps, run through ``python -m analysis``. It
depends on the entry point (analysis/__main__.py, cli.py), the module-level imports of
cli and steps, the imports inside the step's own body and inside the steps functions it
calls, and then on everything those modules import, anywhere in their files (function-level
imports included, so the closure errs on the side of rerunning), with the packages that
hold them. Data files count as code where a module reads them (``DATA``). Editing any file
of the closure reruns the step; a module outside it is never imported by the step (the
pipeline tests check this on a real run).
"""

import ast
from functools import cache
from pathlib import Path

from analysis import paths

PACKAGE = "analysis"
STEPS = "analysis.pipeline.steps"
ENTRY = ("analysis.__main__", "analysis.cli")

# Files a module reads as part of its logic: editing one is editing the code.
DATA = {
    "analysis.setup.schema": sorted(paths.SCHEMAS.glob("*.json")),
    "analysis.setup.materials": [paths.MATERIALS],
    "analysis.engines.lammps.render": [paths.TEMPLATES / "chain.lmp.j2",
                                       paths.TEMPLATES / "chain.data.j2",
                                       *sorted((paths.TEMPLATES / "effects").glob("*.lmp.j2"))],
    "analysis.report.document": [paths.TEMPLATES / "report.md.j2", paths.TEMPLATES / "report.rst.j2",
                              paths.TEMPLATES / "report_ensembles.md.j2",
                              paths.TEMPLATES / "report_disagreements.md.j2",
                              paths.TEMPLATES / "report_design.md.j2",
                              paths.TEMPLATES / "report_dissipation.md.j2"],
    "analysis.captions": sorted(paths.CAPTIONS.glob("*.rst")),
    "analysis.measure.auto_timestep": [paths.ERROR_MODEL],
}


def module_file(module: str) -> Path:
    base = paths.REPO.joinpath(*module.split("."))
    return base / "__init__.py" if base.is_dir() else base.with_suffix(".py")


def _is_module(name: str) -> bool:
    base = paths.REPO.joinpath(*name.split("."))
    return base.is_dir() or base.with_suffix(".py").exists()


def _imported(nodes) -> set[str]:
    """Project modules imported by these AST nodes (and everything inside them)."""
    found = set()
    for node in (n for top in nodes for n in ast.walk(top)):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.split(".")[0] == PACKAGE}
        elif isinstance(node, ast.ImportFrom) and node.module and \
                node.module.split(".")[0] == PACKAGE:
            for alias in node.names:
                sub = f"{node.module}.{alias.name}"
                found.add(sub if _is_module(sub) else node.module)
    return found


def _with_packages(module: str) -> set[str]:
    parts = module.split(".")
    return {".".join(parts[:i]) for i in range(1, len(parts) + 1)}


@cache
def _tree(module: str) -> ast.Module:
    return ast.parse(module_file(module).read_text(), filename=str(module_file(module)))


def _module_level(module: str) -> set[str]:
    body = [n for n in _tree(module).body
            if not isinstance(n, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef)]
    return _imported(body)


def closure(modules, expanded: dict[str, set[str]] | None = None) -> set[str]:
    """The modules, their packages, and everything they import, transitively; a module in
    ``expanded`` contributes the imports given there instead of all of its own."""
    expanded = expanded or {}
    todo = set().union(*(_with_packages(m) for m in modules))
    done: set[str] = set()
    while todo:
        module = todo.pop()
        done.add(module)
        imports = expanded[module] if module in expanded else _imported([_tree(module)])
        for imported in imports:
            todo |= _with_packages(imported) - done
    return done


def _step_functions(step: str) -> list[ast.FunctionDef]:
    """The step's function and the steps functions it calls, transitively."""
    functions = {n.name: n for n in _tree(STEPS).body if isinstance(n, ast.FunctionDef)}
    if step not in functions:
        raise KeyError(f"no step {step!r} in {STEPS}; steps: {', '.join(sorted(functions))}")
    todo, seen = [step], set()
    while todo:
        name = todo.pop()
        seen.add(name)
        called = {n.id for n in ast.walk(functions[name]) if isinstance(n, ast.Name)}
        todo += sorted((called & functions.keys()) - seen)
    return [functions[name] for name in sorted(seen)]


def _steps_called_by(module: str) -> set[str]:
    """The steps functions a module other than steps calls, as ``steps.<name>``."""
    functions = {n.name for n in _tree(STEPS).body if isinstance(n, ast.FunctionDef)}
    return {n.attr for n in ast.walk(_tree(module)) if isinstance(n, ast.Attribute)
            and isinstance(n.value, ast.Name) and n.value.id == "steps"} & functions


def step_modules(step: str) -> set[str]:
    """Every project module the step may import: a module the step reaches that calls back
    into steps (``steps.<name>``) brings in those functions' imports too."""
    step_imports = _module_level(STEPS) | _imported(_step_functions(step))
    entry = set().union(*(_module_level(m) for m in ENTRY))
    while True:
        modules = closure(set(ENTRY) | entry | {STEPS}, expanded={STEPS: step_imports})
        called = set().union(*(_steps_called_by(m) for m in modules - {STEPS, *ENTRY}))
        more = set().union(*(_imported(_step_functions(name)) for name in called))
        if more <= step_imports:
            return modules
        step_imports |= more


def module_files(modules) -> list[str]:
    """The files of these modules and of everything they import, relative to the repository:
    the code inputs of a rule that runs a script outside the steps (e.g. a benchmark)."""
    found = closure(set(modules))
    files = {module_file(m) for m in found} | {f for m in found for f in DATA.get(m, [])}
    return sorted(str(Path(f).relative_to(paths.REPO)) for f in files)


def step_files(step: str) -> list[str]:
    """The step's code inputs: its modules' files and the data files they read, relative to
    the repository, sorted."""
    modules = step_modules(step)
    files = {module_file(m) for m in modules}
    for module in modules:
        files |= set(DATA.get(module, []))
    return sorted(str(f.relative_to(paths.REPO)) for f in files)
