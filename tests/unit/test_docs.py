"""Docs that cannot drift: docs/layout.md names every module of analysis/ and every rule file,
and the README's layout section names every room."""

import re

from analysis.paths import REPO

LAYOUT = (REPO / "docs/layout.md").read_text()


def modules() -> list[str]:
    """Every module of analysis/, as its path inside analysis/ (a package's __init__.py only
    where it holds more than a docstring)."""
    found = []
    for path in sorted((REPO / "analysis").rglob("*.py")):
        relative = str(path.relative_to(REPO / "analysis"))
        if path.name == "__init__.py":
            body = re.sub(r'^"""(.|\n)*?"""', "", path.read_text()).strip()
            if not body:
                continue
        found.append(relative)
    return found


def named(module: str, text: str) -> bool:
    """A module is named by its path inside analysis/ in backticks."""
    return f"`{module}`" in text


def test_the_layout_page_names_every_module():
    missing = [m for m in modules() if not named(m, LAYOUT)]
    assert not missing, f"docs/layout.md does not name: {', '.join(missing)}"


def test_the_layout_page_names_every_rule_file():
    rules = sorted(p.name for p in (REPO / "rules").glob("*.smk"))
    assert rules and all(f"`rules/{r}`" in LAYOUT for r in rules)


def test_the_readme_names_every_room_and_points_to_the_layout_page():
    readme = (REPO / "README.md").read_text()
    section = readme[readme.index("## Layout"):]
    section = section[:section.index("\n## ", 1)]
    rooms = sorted({p.relative_to(REPO / "analysis").parts[0] for p in (REPO / "analysis").iterdir()
                    if p.is_dir() and (p / "__init__.py").exists()})
    assert all(f"`{room}/`" in section for room in rooms), rooms
    assert "`runner.py`" in section and "docs/layout.md" in section


def test_the_check_can_fail():
    assert not named("studies/nothing.py", LAYOUT)
