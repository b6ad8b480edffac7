"""Reading YAML input files and validating them against the closed schemas in inputs/schemas/.

Stricter than YAML and JSON Schema are by themselves, because a silently misread input is
worse than a refused one: a key given twice (at any depth) is an error, not "the last one
wins"; NaN and infinity are refused wherever a number is expected; an "integer" must be
written as one (8, not 8.0)."""

import json
import math
import re
from functools import cache
from pathlib import Path

import jsonschema
import yaml

from analysis.errors import InputError
from analysis.paths import SCHEMAS


class _Loader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # libyaml's parser: 5x faster
    """SafeLoader that reads 1e9 and 193.0e9 as floats, as YAML 1.2 does (PyYAML's
    YAML 1.1 rules need a signed exponent and would make them strings)."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


class DuplicateKey(yaml.MarkedYAMLError):
    pass


def _mapping_without_duplicates(loader, node, deep=False):
    seen = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            raise DuplicateKey(problem=f"key '{key}' is given twice", problem_mark=key_node.start_mark)
        seen.add(key)
    return loader.construct_mapping(node, deep=deep)


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _mapping_without_duplicates)

# "integer" means a number written as an integer (8, not 8.0 or true).
_TYPES = jsonschema.Draft202012Validator.TYPE_CHECKER.redefine(
    "integer", lambda _, value: isinstance(value, int) and not isinstance(value, bool))
_Validator = jsonschema.validators.extend(jsonschema.Draft202012Validator, type_checker=_TYPES)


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
    if error.validator == "enum":
        return f"use one of {', '.join(map(str, error.validator_value))}"
    if error.validator == "uniqueItems":
        return "give each item once"
    return f"see {error.validator} in the schema"


def read_yaml(path) -> object:
    """Parse a YAML file; a missing file or a syntax error becomes an InputError."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(path, "", f"cannot read the file ({exc.strerror})",
                         "check the path") from None
    except UnicodeDecodeError as exc:
        raise InputError(path, "", f"not UTF-8 text (byte {exc.start})",
                         "save the file as UTF-8") from None
    try:
        return yaml.load(text, Loader=_Loader)
    except DuplicateKey as exc:
        raise InputError(path, f"line {exc.problem_mark.line + 1}", exc.problem,
                         "keep one of the two (YAML would silently take the last)") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark else "(syntax)"
        raise InputError(path, where, f"not valid YAML ({getattr(exc, 'problem', exc)})",
                         "correct the YAML syntax") from None


def _non_finite(data, where=()):
    """The key path of the first NaN or infinite number in data, or None."""
    if isinstance(data, float) and not math.isfinite(data):
        return where
    items = data.items() if isinstance(data, dict) else enumerate(data) \
        if isinstance(data, list) else ()
    for key, value in items:
        found = _non_finite(value, (*where, key))
        if found is not None:
            return found
    return None


@cache  # a schema file is read and its validator built once per process
def _validator(schema_path: Path):
    return _Validator(json.loads(schema_path.read_text()))


def validate(data, schema_name: str, path) -> None:
    """Validate data against inputs/schemas/<schema_name>; raise InputError on the first error."""
    bad = _non_finite(data)
    if bad is not None:
        raise InputError(path, _key_of(bad), "is not a finite number (NaN or infinity)",
                         "give a finite number")
    errors = sorted(_validator(SCHEMAS / schema_name).iter_errors(data),
                    key=lambda e: list(e.absolute_path))
    if errors:
        error = errors[0]
        raise InputError(path, _key_of(error.absolute_path), error.message, _fix_for(error))


def load_validated(path, schema_name: str):
    data = read_yaml(path)
    validate(data, schema_name, path)
    return data
