"""The house: analysis/ is laid out in the order data flows, and each room imports only from
the rooms before it (README, "Layout")."""

import ast
from pathlib import Path

from analysis.paths import REPO

ROOMS = ["setup", "model", "engines", "measure", "runner", "plots", "paper", "studies", "report",
         "pipeline"]  # in the order data flows
# importable anywhere; they import only base modules
BASE = {"captions", "errors", "files", "paths", "progress", "provenance", "templating"}
ENTRY = {"__main__", "cli", "api", "warm"}         # the front doors: may import anything


def modules():
    for path in sorted((REPO / "analysis").rglob("*.py")):
        parts = path.relative_to(REPO).with_suffix("").parts
        yield ".".join(p for p in parts if p != "__init__"), path


def imports(path: Path) -> set[str]:
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            found |= {f"{node.module}.{a.name}" for a in node.names} | {node.module}
    return {m for m in found if m.startswith("analysis.")}


def room(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "package"


def test_every_module_lives_in_a_room_or_the_base():
    loose = {room(m) for m, _ in modules()} - set(ROOMS) - BASE - ENTRY - {"package"}
    assert not loose, f"modules outside the rooms: {sorted(loose)}"


def violations(items) -> list[str]:
    """'module imports other' for every import that breaks the layering."""
    wrong = []
    for module, path in items:
        here = room(module)
        if here in ENTRY or here == "package":
            continue
        for imported in sorted(imports(path)):
            there = room(imported)
            if here in BASE:
                allowed = there in BASE
            else:
                allowed = there in BASE or (there in ROOMS and ROOMS.index(there) <= ROOMS.index(here))
            if not allowed:
                wrong.append(f"{module} imports {imported}")
    return wrong


def test_rooms_import_only_from_rooms_before_them():
    wrong = violations(modules())
    assert not wrong, "\n".join(wrong)


def test_lammps_steps_do_not_import_each_other():
    """render, run and dumps are separate pipeline steps: touching one must not rerun the
    others, so they share only the names in analysis/engines/lammps/__init__.py."""
    steps = {"render", "run", "dumps"}
    for name in steps:
        path = REPO / "analysis/engines/lammps" / f"{name}.py"
        siblings = {m.split(".")[3] for m in imports(path)
                    if m.startswith("analysis.engines.lammps.") and m.count(".") >= 3}
        assert not siblings & (steps - {name}), f"{name} imports {siblings}"


def test_layer_check_catches_upward_and_base_imports(tmp_path):
    """The check itself can fail: a measure module importing the paper, and a base module
    importing a room, are both reported."""
    upward, base = tmp_path / "up.py", tmp_path / "base.py"
    upward.write_text("from analysis.paper import claims\n")
    base.write_text("def f():\n    from analysis.setup import scenes\n")
    found = violations([("analysis.measure.up", upward), ("analysis.files", base)])
    assert "analysis.measure.up imports analysis.paper.claims" in found
    assert "analysis.files imports analysis.setup.scenes" in found


def import_graph(items) -> dict[str, set[str]]:
    """module -> the project modules it imports (module- or function-level), as modules."""
    known = {m for m, _ in items}
    graph = {}
    for module, path in items:
        targets = set()
        for name in imports(path):
            while name not in known and "." in name:
                name = name.rsplit(".", 1)[0]
            if name in known and name != module:
                targets.add(name)
        graph[module] = targets
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Every import loop of the graph, each as the modules around it (Tarjan's strongly
    connected components of more than one module)."""
    index, low, stack, on, found, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_no_module_imports_itself_through_others():
    """No import loop, function-level imports included (a package's __init__ is its own
    module: analysis imports nothing but the base)."""
    assert cycles(import_graph(list(modules()))) == []


def test_the_loop_check_can_fail():
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_the_api_stands_on_the_run_layer_not_the_pipeline():
    assert not {m for m in imports(REPO / "analysis/api.py")
                if m.startswith("analysis.pipeline")}
