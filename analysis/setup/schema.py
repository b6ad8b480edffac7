"""Reading YAML input files and validating them against the closed schemas in inputs/schemas/."""

import json
import re
from pathlib import Path

import jsonschema
import yaml

from analysis.errors import InputError
from analysis.paths import SCHEMAS


class _Loader(yaml.SafeLoader):
    """SafeLoader that reads 1e9 and 193.0e9 as floats, as YAML 1.2 does (PyYAML's
    YAML 1.1 rules need a signed exponent and would make them strings)."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


def _key_of(path_items) -> str:
    key = ""
    for item in path_items:
        key += f"[{item}]" if isinstance(item, int) else (f".{item}" if key else str(item))
    return key


def _fix_for(error: jsonschema.ValidationError) -> str:
    if error.validator == "additionalProperties":
        return "remove the key or correct its spelling (the schema is closed)"
    if error.validator == "required":
        return "add the missing key"
    if error.validator in ("type", "minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum"):
        return f"give a value that satisfies '{error.validator}: {error.validator_value}'"
    if error.validator == "pattern":
        return f"use only characters matching {error.validator_value}"
    return f"see {error.validator} in the schema"


def read_yaml(path) -> object:
    """Parse a YAML file; a missing file or a syntax error becomes an InputError."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise InputError(path, "", f"cannot read the file ({exc.strerror})",
                         "check the path") from None
    try:
        return yaml.load(text, Loader=_Loader)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark else "(syntax)"
        raise InputError(path, where, f"not valid YAML ({getattr(exc, 'problem', exc)})",
                         "correct the YAML syntax") from None


def validate(data, schema_name: str, path) -> None:
    """Validate data against inputs/schemas/<schema_name>; raise InputError on the first error."""
    schema = json.loads((SCHEMAS / schema_name).read_text())
    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(validator.iter_errors(data), key=lambda e: list(e.absolute_path))
    if errors:
        error = errors[0]
        raise InputError(path, _key_of(error.absolute_path), error.message, _fix_for(error))


def load_validated(path, schema_name: str):
    data = read_yaml(path)
    validate(data, schema_name, path)
    return data
