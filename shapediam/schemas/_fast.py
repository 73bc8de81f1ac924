"""One-pass predicates compiled from the shipped schemas: a fast path for valid files.

jsonschema spends tens of microseconds per value (a 10^5-vertex parts file
took 17 s on a loaded machine, an 8191-node plan 8 s). The schemas here use
a small part of JSON Schema, so each compiles to a plain Python predicate
that *implies* validity: when it accepts a document, the document is valid
and jsonschema need not run; when it rejects one, jsonschema decides and
writes the message. A predicate may reject valid data (a numpy float where
a number is expected, a dict subclass); it never accepts invalid data.

Supported: ``type`` (number, integer, string, boolean, array, object),
``minimum``, ``exclusiveMinimum``, ``pattern``, ``minLength``, ``items``,
``minItems``, ``maxItems``, ``uniqueItems`` (of strings), ``properties``,
``required``, ``additionalProperties: false``, local ``$ref`` (recursive
too), ``oneOf``/``not``/``if`` of required-key tests, ``then``, ``else``.
Any other keyword makes that subschema uncompilable (None). Keys starting
with ``x-`` and ``description`` are annotations.
"""

from __future__ import annotations

import math
import re

__all__ = ["Compiler", "resolve"]

_ANNOTATIONS = ("description", "title", "$schema", "$id", "$defs")


def resolve(schema, root):
    """Follow local ``$ref`` s (``#/$defs/...``) to the schema they name."""
    while isinstance(schema, dict) and "$ref" in schema:
        ref = schema["$ref"]
        if not ref.startswith("#/"):
            return schema
        node = root
        for key in ref[2:].split("/"):
            node = node[key]
        schema = node
    return schema


def _number(x) -> bool:
    return (type(x) is float and math.isfinite(x)) or type(x) is int


def _keys(schema) -> set:
    return {k for k in schema if not k.startswith("x-") and k not in _ANNOTATIONS}


def _exact_required(schema):
    """An exact test for ``{"required": [...]}``, with ``"type": "object"`` or ``"array"`` optional."""
    if not isinstance(schema, dict) or _keys(schema) - {"type", "required"}:
        return None
    kind, need = schema.get("type"), set(schema.get("required", ()))
    if kind == "array" and not need:
        return lambda x: isinstance(x, list)
    if kind == "object":
        return lambda x: isinstance(x, dict) and need <= x.keys()
    if kind is None:
        return lambda x: not isinstance(x, dict) or need <= x.keys()
    return None


class Compiler:
    """Compiles the subschemas of one root schema, sharing recursive references."""

    def __init__(self, root: dict):
        self.root = root
        self._done: dict[int, object] = {}
        self._busy: set[int] = set()

    def __call__(self, schema):
        """The predicate of ``schema`` (a subschema of the root), or None."""
        schema = resolve(schema, self.root)
        key = id(schema)
        if key in self._done:
            return self._done[key]
        if key in self._busy:
            # A recursive reference: look the predicate up when it runs.
            return lambda x: (self._done.get(key) or (lambda _: False))(x)
        self._busy.add(key)
        try:
            pred = self._compile(schema)
        finally:
            self._busy.discard(key)
        self._done[key] = pred
        return pred

    def _compile(self, schema):
        if not isinstance(schema, dict):
            return None
        keys = _keys(schema)
        if keys & {"if", "not", "oneOf"}:
            return self._branches(schema, keys)
        kind = schema.get("type")
        if kind in ("number", "integer") and keys <= {"type", "minimum", "exclusiveMinimum"}:
            low, strict = schema.get("minimum", -math.inf), schema.get("exclusiveMinimum", -math.inf)
            base = _number if kind == "number" else (lambda x: type(x) is int)
            return lambda x: base(x) and x >= low and x > strict
        if kind == "boolean" and keys == {"type"}:
            return lambda x: type(x) is bool
        if kind == "string" and keys <= {"type", "pattern", "minLength"}:
            pat = re.compile(schema["pattern"]) if "pattern" in schema else None
            low = schema.get("minLength", 0)
            return lambda x: type(x) is str and len(x) >= low and (pat is None or pat.search(x) is not None)
        if kind == "array" and keys <= {"type", "minItems", "maxItems", "items", "uniqueItems"}:
            item = self(schema["items"]) if "items" in schema else (lambda v: True)
            if item is None:
                return None
            lo, hi = schema.get("minItems", 0), schema.get("maxItems", math.inf)
            unique = bool(schema.get("uniqueItems"))

            def array(x):
                if type(x) is not list or not lo <= len(x) <= hi or not all(item(v) for v in x):
                    return False
                # Only strings are compared (JSON Schema's equality differs from Python's for 1 and 1.0, True).
                return not unique or (all(type(v) is str for v in x) and len(set(x)) == len(x))

            return array
        if kind == "object" and keys <= {"type", "required", "additionalProperties", "properties"} \
                and schema.get("additionalProperties", True) in (True, False):
            props = {k: self(v) for k, v in schema.get("properties", {}).items()}
            if any(f is None for f in props.values()):
                return None
            need, closed = set(schema.get("required", ())), schema.get("additionalProperties", True) is False
            return lambda x: (type(x) is dict and need <= x.keys() and (not closed or x.keys() <= props.keys())
                              and all(props[k](v) for k, v in x.items() if k in props))
        return None

    def _branches(self, schema, keys):
        rest = keys - {"if", "then", "else", "not", "oneOf"}
        base = self._compile({k: schema[k] for k in rest}) if rest else (lambda x: True)
        # "not", "if" and "oneOf" need exact tests, not just sufficient ones.
        forbid = _exact_required(schema["not"]) if "not" in schema else (lambda x: False)
        cond = _exact_required(schema["if"]) if "if" in schema else (lambda x: True)
        then = self(schema["then"]) if "then" in schema else (lambda x: True)
        other = self(schema["else"]) if "else" in schema else (lambda x: True)
        one = [_exact_required(s) for s in schema.get("oneOf", [])]
        if None in (base, forbid, cond, then, other) or None in one:
            return None
        return lambda x: (base(x) and not forbid(x) and (then(x) if cond(x) else other(x))
                          and (not one or sum(1 for t in one if t(x)) == 1))
