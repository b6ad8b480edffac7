"""The one Jinja2 environment of the project (templates/), and its filters."""

from functools import cache

import jinja2

from analysis.paths import TEMPLATES


def full(value) -> str:
    """A float written with every digit needed to read back the same double (repr)."""
    return repr(float(value))


@cache  # one environment per process: it compiles each template once
def environment() -> jinja2.Environment:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(TEMPLATES),
                             undefined=jinja2.StrictUndefined, trim_blocks=True,
                             lstrip_blocks=True, keep_trailing_newline=True)
    env.filters["full"] = full
    return env


def render(template: str, context: dict) -> str:
    return environment().get_template(template).render(context)
