"""JSON Schemas of shapediam's files, and one-line messages for what breaks them.

The schemas (``parts.json``, ``function.json``, ``plan.json``,
``segments.json`` in this package) describe the structure of each file:
which keys exist, which are required, and the types of their values. The
readers (:func:`shapediam.io.parse_parts`, :func:`shapediam.recognition.plan.plan_from_json`,
:func:`shapediam.geometry.functions.parse_function`,
:func:`shapediam.shape.segments.parse_segments`) check a file against its schema
first and then check what a schema cannot say (distinct names, geometry,
coverage of ``[0, pi)``). ``docs/formats.md`` documents every format.

A valid file is recognised by predicates compiled from the same schemas
(:mod:`shapediam.schemas._fast`, one pass in plain Python); jsonschema checks
every file they do not accept and writes the messages, so the schemas stay
the one definition of each format.

Validators ignore keys starting with ``x-``; the messages use them:
``"x-must"`` is the phrase for what a value must be ("a list of [x, y]
number pairs"), ``"x-lift"`` the phrase for the enclosing value (a bad
coordinate reports its whole pair), and ``"x-hidden"`` marks an accepted key
that the "expected ..." list of an unknown-key message leaves out (reserved
or informational keys).
"""

from __future__ import annotations

import copy
import json
from functools import lru_cache
from importlib import resources

from shapediam.errors import FileFormatError, InvalidInputError
from shapediam.schemas._fast import Compiler, resolve

__all__ = ["SCHEMAS", "ARC_SCHEMAS", "load_schema", "check", "first_error", "describe", "is_valid_fast"]

SCHEMAS = ("parts", "function", "plan", "segments", "orient")  # orient: output of `shapediam orient` only
#: Schemas of the generalized (arc) forms, documented in docs/formats.md, "Generalized parts".
ARC_SCHEMAS = ("arc_function",)

# Arrays whose items a message names as "<label> <index>" rather than "key[index]".
_LABELS = {"parts": "part", "pieces": "piece"}

_TYPE_WORDS = {"object": "an object", "array": "a list", "number": "a number", "integer": "an integer",
               "string": "a string", "boolean": "true or false", "null": "null"}


def load_schema(name: str) -> dict:
    """The schema ``name`` (one of :data:`SCHEMAS`) as a new dict.

    Raises
    ------
    InvalidInputError
        ``name`` is not one of :data:`SCHEMAS`.
    """
    return copy.deepcopy(_schema(name))


@lru_cache(maxsize=None)
def _schema(name: str) -> dict:
    if name not in SCHEMAS + ARC_SCHEMAS:
        raise InvalidInputError(f"unknown schema {name!r}; choose from {', '.join(SCHEMAS + ARC_SCHEMAS)}")
    text = resources.files(__name__).joinpath(f"{name}.json").read_text(encoding="utf-8")
    return json.loads(text)


def _import_jsonschema():
    """Import jsonschema without its optional ``rfc3987_syntax`` format helper.

    When installed (JupyterLab's dependencies bring it), that helper builds a
    parser at import time: 4 s of CPU (measured here) on every command that
    reads a file. shapediam's schemas use no ``format``, so jsonschema is imported
    with the helper hidden (jsonschema then leaves its ``iri`` formats
    unchecked unless ``rfc3987`` is installed); nothing changes once
    jsonschema is imported, and the helper stays importable for others.
    """
    import sys

    if "jsonschema" not in sys.modules and "rfc3987_syntax" not in sys.modules:
        sys.modules["rfc3987_syntax"] = None  # makes "import rfc3987_syntax" raise ImportError
        try:
            import jsonschema  # noqa: F401
        finally:
            del sys.modules["rfc3987_syntax"]
    import jsonschema

    return jsonschema


@lru_cache(maxsize=None)
def _validator(name: str):
    Draft202012Validator = _import_jsonschema().Draft202012Validator

    schema = _schema(name)
    Draft202012Validator.check_schema(schema)
    return Draft202012Validator(schema)


def _order(error) -> tuple:
    # Document order (list items by index), the enclosing object before its
    # members, and at one place an unknown key before a missing one: a typo
    # such as "verts" explains the missing "vertices". A "not" (a node both a
    # grasp and a leaf) explains the unknown keys it causes.
    path = tuple((0, k, "") if isinstance(k, int) else (1, 0, str(k)) for k in error.absolute_path)
    rank = {"not": -1, "additionalProperties": 0, "required": 1}.get(error.validator, 2)
    return path, rank


def _errors(name: str, data) -> list:
    comp = _compiler(name)
    return sorted(_validator(name).iter_errors(_thin(data, comp.root, comp)), key=_order)


@lru_cache(maxsize=None)
def _compiler(name: str) -> Compiler:
    return Compiler(_schema(name))


def is_valid_fast(name: str, data) -> bool:
    """True only if ``data`` is valid under schema ``name``, decided without jsonschema (see ``_fast``)."""
    comp = _compiler(name)
    pred = comp(comp.root)
    return pred is not None and pred(data)


def _thin(data, schema, comp: Compiler, depth: int = 0):
    """``data`` with every long list of items the fast path accepts cut to its first items.

    A large file with one error is then checked by jsonschema in moments; a
    list holding a bad item is kept whole, so every message is jsonschema's.
    """
    schema = resolve(schema, comp.root)
    if not isinstance(schema, dict) or depth > 200:
        return data
    if "if" in schema and isinstance(schema["if"], dict) and set(schema["if"]) <= {"type", "required"}:
        kind = {"object": dict, "array": list}.get(schema["if"].get("type"), object)
        holds = isinstance(data, kind) and all(isinstance(data, dict) and k in data
                                               for k in schema["if"].get("required", ()))
        branch = schema.get("then" if holds else "else")
        if branch is not None:
            return _thin(data, branch, comp, depth + 1)
    if isinstance(data, list) and isinstance(schema.get("items"), dict) and not schema.get("uniqueItems"):
        item = comp(schema["items"])
        if item is not None and len(data) > 4 and all(item(x) for x in data):
            return data[: max(4, schema.get("minItems", 0))]
        return [_thin(x, schema["items"], comp, depth + 1) for x in data]
    if isinstance(data, dict) and isinstance(schema.get("properties"), dict):
        props = schema["properties"]
        return {k: _thin(v, props[k], comp, depth + 1) if k in props else v for k, v in data.items()}
    return data


def _where(path, instance_root) -> str:
    """``["parts", 0, "vertices", 2]`` -> ``part 0 ('tri'): vertices[2]``."""
    out, cur, node, keys = [], "", instance_root, list(path)
    i = 0
    while i < len(keys):
        k = keys[i]
        # A top-level list (several function records) labels its items too.
        labelled = (isinstance(k, str) and k in _LABELS and i + 1 < len(keys) and isinstance(keys[i + 1], int))
        if labelled or (i == 0 and isinstance(k, int)):
            if cur:
                out.append(cur)
                cur = ""
            container, j, step = (node.get(k) if isinstance(node, dict) else None, keys[i + 1], 2) if labelled \
                else (node, k, 1)
            label = f"{_LABELS[k] if labelled else 'record'} {j}"
            try:
                node = container[j]
            except (IndexError, KeyError, TypeError):
                node = None
            name = node.get("name") if isinstance(node, dict) else None
            if isinstance(name, str) and name.strip():
                label += f" ({name!r})"
            out.append(label)
            i += step
            continue
        cur += f"[{k}]" if isinstance(k, int) else (f".{k}" if cur else k)
        try:
            node = node[k]
        except (IndexError, KeyError, TypeError):
            node = None
        i += 1
    if cur:
        out.append(cur)
    return ": ".join(out)


def _short(value, limit: int = 40) -> str:
    text = json.dumps(value, allow_nan=True, default=repr) if not isinstance(value, str) else repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def describe(error, data) -> str:
    """One line for a validation error: where, then what is wrong."""
    schema = error.schema if isinstance(error.schema, dict) else {}
    path, instance = list(error.absolute_path), error.instance
    if "x-lift" in schema and path:
        # A bad coordinate is reported as its whole pair: "vertices[2] must be an [x, y] pair".
        path, schema = path[:-1], {"x-must": schema["x-lift"]}
        instance = data
        for k in path:
            instance = instance[k]
    where = _where(path, data)
    if error.validator == "additionalProperties":
        # Reserved keys ("x-hidden") are accepted but not suggested.
        props = schema.get("properties", {})
        allowed = [k for k, v in props.items() if not (isinstance(v, dict) and v.get("x-hidden"))]
        unknown = [k for k in error.instance if k not in props]
        keys = ", ".join(repr(k) for k in unknown)
        what = f"unknown key{'s' if len(unknown) > 1 else ''} {keys} (expected {', '.join(allowed)})"
    elif error.validator == "required" and "x-must" not in schema:
        missing = [k for k in error.validator_value if not (isinstance(error.instance, dict) and k in error.instance)]
        what = f"missing key {missing[0]!r}" if missing else error.message
    else:
        must = schema.get("x-must")
        if must is None:
            if error.validator == "type":
                must = _TYPE_WORDS.get(error.validator_value, f"of type {error.validator_value}")
            elif error.validator == "minItems":
                must = f"a list of at least {error.validator_value} item{'s' if error.validator_value != 1 else ''}"
            elif error.validator == "maxItems":
                must = f"a list of at most {error.validator_value} items"
            elif error.validator in ("minimum", "exclusiveMinimum"):
                must = f"{'>' if error.validator == 'exclusiveMinimum' else '>='} {error.validator_value}"
            elif error.validator == "uniqueItems":
                must = "a list without repeats"
            else:
                return f"{where}: {error.message}" if where else error.message
        what = f"must be {must}, got {_short(instance)}"
        return f"{where} {what}" if where else what
    return f"{where}: {what}" if where else what


def check(name: str, data, source: str) -> None:
    """Raise :class:`FileFormatError` ``"<source>: <where>: <what>"`` unless ``data`` fits schema ``name``."""
    try:
        if is_valid_fast(name, data):
            return
        errors = _errors(name, data)
    except RecursionError:
        # The validator recurses a few frames per nesting level, so depths the
        # JSON parser accepted can still exhaust the stack; no valid file nests so deep.
        raise FileFormatError(f"{source}: nested too deeply to be a shapediam file") from None
    if errors:
        first = errors[0]
        text = describe(first, data)
        if first.validator == "additionalProperties":
            # An unknown key beside a missing one is usually its misspelling: name both.
            missing = [e for e in errors[1:] if e.validator == "required" and e.absolute_path == first.absolute_path
                       and "x-must" not in e.schema]
            if missing:
                keys = [k for k in missing[0].validator_value if k not in first.instance]
                if keys:
                    text += f"; missing key {keys[0]!r}"
        raise FileFormatError(f"{source}: {text}")
