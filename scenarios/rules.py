"""One declaration per file format: field rules, their errors and their JSON Schema.

A format is declared once, as a tree of rules (:class:`Object`, :class:`Number`,
:class:`Vector`, ...). The same tree

- checks a document read from disk (:meth:`Document.read`: the error names the file, the
  field path such as ``surfaces[3].size[1]`` and what was expected),
- checks a value built in code (the dataclasses check their own fields with it), and
- prints the format's JSON Schema (:meth:`Document.schema`) for people who edit files.

Rules raise :class:`Invalid` (a field path and what was expected); a :class:`Document`
turns it into the format's own exception. Numbers are SI units unless a field's
description says otherwise.
"""

from __future__ import annotations

import math
import numbers
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .files import read_json, write_text_atomic


class Invalid(Exception):
    """A value that breaks a rule: ``path`` (a JSON path, "" for the value itself) and ``what``."""

    def __init__(self, path: str, what: str) -> None:
        super().__init__(f"{path}: {what}" if path else what)
        self.path, self.what = path, what


def _did_you_mean(unknown: list[str], known) -> str:
    """`` (did you mean 'center'?)`` for the unknown keys close to a known one, else ``""``."""
    import difflib

    pairs = [(k, difflib.get_close_matches(str(k), list(known), n=1, cutoff=0.6)) for k in unknown]
    near = [f"{k!r} -> {m[0]!r}" for k, m in pairs if m]
    if not near:
        return ""
    if len(near) == 1 and len(unknown) == 1:
        return f" (did you mean {pairs[0][1][0]!r}?)"
    return f" (did you mean {', '.join(near)}?)"


def _join(path: str, key: str | int) -> str:
    if isinstance(key, int):
        return f"{path}[{key}]"
    return f"{path}.{key}" if path else key


class Rule:
    """A check of one value: :meth:`check` returns the value normalised (floats, tuples)."""

    description: str = ""

    def check(self, value: Any, path: str = "") -> Any:
        raise NotImplementedError

    def schema(self) -> dict:
        raise NotImplementedError

    def _described(self, schema: dict) -> dict:
        return {**schema, "description": self.description} if self.description else schema


def _is_number(value) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


@dataclass(frozen=True)
class Number(Rule):
    """A finite number in ``[lo, hi]`` (``lo`` excluded when ``lo_open``); an integer when
    ``integer``; ``"inf"``, ``"-inf"`` and infinite floats accepted when ``infinite``."""

    lo: float = -math.inf
    hi: float = math.inf
    lo_open: bool = False
    integer: bool = False
    infinite: bool = False
    noun: str = ""
    description: str = ""

    def check(self, value, path=""):
        if self.infinite and value in ("inf", "-inf"):
            return float(value)
        noun = self.noun or ("an integer" if self.integer else "a number")
        if not _is_number(value):
            raise Invalid(path, f"expected {noun}, got {value!r}")
        v = float(value)
        if math.isinf(v) and self.infinite:
            return v
        if not math.isfinite(v):
            raise Invalid(path, f"expected a finite number, got {value!r}")
        if self.integer and v != int(v):
            raise Invalid(path, f"expected {noun}{self._bounds()}, got {value!r}")
        if v < self.lo or (self.lo_open and v <= self.lo) or v > self.hi:
            raise Invalid(path, f"expected {noun}{self._bounds()}, got {value!r}")
        return int(v) if self.integer else v

    def _bounds(self) -> str:
        text = ""
        if self.lo > -math.inf:
            text = f" > {self.lo:g}" if self.lo_open else f" >= {self.lo}"
        if self.hi < math.inf:
            text += f" and <= {self.hi}" if text else f" <= {self.hi}"
        return text

    def schema(self):
        out: dict = {"type": "integer" if self.integer else "number"}
        if self.lo > -math.inf:
            out["exclusiveMinimum" if self.lo_open else "minimum"] = self.lo
        if self.hi < math.inf:
            out["maximum"] = self.hi
        if self.infinite:
            out = {"anyOf": [out, {"enum": ["inf", "-inf"]}]}
        return self._described(out)


@dataclass(frozen=True)
class String(Rule):
    """A string (non-empty unless ``empty``)."""

    empty: bool = False
    description: str = ""

    def check(self, value, path=""):
        if not isinstance(value, str) or (not value and not self.empty):
            raise Invalid(path, f"expected {'a' if self.empty else 'a non-empty'} string, got {value!r}")
        return value

    def schema(self):
        return self._described({"type": "string"} if self.empty else {"type": "string", "minLength": 1})


@dataclass(frozen=True)
class Choice(Rule):
    """One of ``values`` (strings)."""

    values: tuple[str, ...]
    description: str = ""

    def check(self, value, path=""):
        if not isinstance(value, str) or value not in self.values:
            raise Invalid(path, f"expected one of {list(self.values)}, got {value!r}")
        return value

    def schema(self):
        return self._described({"enum": list(self.values)})


@dataclass(frozen=True)
class Const(Rule):
    """Exactly ``value`` (a format name, a version)."""

    value: Any
    description: str = ""

    def check(self, value, path=""):
        if type(value) is not type(self.value) or value != self.value:
            raise Invalid(path, f"expected {self.value!r}, got {value!r}")
        return value

    def schema(self):
        return self._described({"const": self.value})


@dataclass(frozen=True)
class Boolean(Rule):
    description: str = ""

    def check(self, value, path=""):
        if not isinstance(value, (bool, np.bool_)):
            raise Invalid(path, f"expected true or false, got {value!r}")
        return bool(value)

    def schema(self):
        return self._described({"type": "boolean"})


@dataclass(frozen=True)
class Nullable(Rule):
    """``null`` (None) or a value of ``rule``."""

    rule: Rule
    description: str = ""

    def check(self, value, path=""):
        return None if value is None else self.rule.check(value, path)

    def schema(self):
        return self._described({"anyOf": [self.rule.schema(), {"type": "null"}]})


@dataclass(frozen=True)
class Vector(Rule):
    """A list of ``n`` numbers, each checked by ``item``; a tuple of floats."""

    n: int
    item: Number = Number()
    description: str = ""

    def check(self, value, path=""):
        if isinstance(value, np.ndarray):
            value = value.tolist() if value.ndim == 1 else value
        if not isinstance(value, (list, tuple)) or len(value) != self.n:
            raise Invalid(path, f"expected a list of {self.n} numbers, got {value!r}")
        return tuple(self.item.check(v, _join(path, i)) for i, v in enumerate(value))

    def schema(self):
        return self._described({"type": "array", "items": self.item.schema(), "minItems": self.n, "maxItems": self.n})


@dataclass(frozen=True)
class Array(Rule):
    """Finite numbers of ``shape`` (``-1``: any length on that axis); a float array."""

    shape: tuple[int, ...]
    description: str = ""

    def check(self, value, path=""):
        shown = tuple("n" if s < 0 else s for s in self.shape)
        try:
            arr = np.array(value, dtype=float)
        except (TypeError, ValueError):
            raise Invalid(path, f"expected numbers of shape {shown}") from None
        ok = arr.ndim == len(self.shape) and all(s < 0 or s == a for s, a in zip(self.shape, arr.shape, strict=False))
        if not ok or not np.all(np.isfinite(arr)):
            raise Invalid(path, f"expected finite numbers of shape {shown}, got shape {arr.shape}")
        return arr

    def schema(self):
        out: dict = {"type": "number"}
        for s in reversed(self.shape):
            out = {"type": "array", "items": out, **({} if s < 0 else {"minItems": s, "maxItems": s})}
        return self._described(out)


@dataclass(frozen=True)
class ListOf(Rule):
    """A list of values of ``item`` (non-empty when ``nonempty``); a tuple. ``noun`` names
    the items in the error."""

    item: Rule
    nonempty: bool = False
    noun: str = "items"
    description: str = ""

    def check(self, value, path=""):
        if not isinstance(value, (list, tuple)) or (self.nonempty and not value):
            raise Invalid(path, f"expected a {'non-empty ' if self.nonempty else ''}list of {self.noun}")
        return tuple(self.item.check(v, _join(path, i)) for i, v in enumerate(value))

    def schema(self):
        out = {"type": "array", "items": self.item.schema()}
        return self._described({**out, "minItems": 1} if self.nonempty else out)


@dataclass(frozen=True)
class MapOf(Rule):
    """An object whose keys are names (``key``: what they name) and values of ``value``."""

    value: Rule
    key: str = "name"
    description: str = ""

    def check(self, value, path=""):
        if not isinstance(value, Mapping) or not all(isinstance(k, str) for k in value):
            raise Invalid(path, f"expected an object {self.key} -> value")
        return {k: self.value.check(v, _join(path, k)) for k, v in value.items()}

    def schema(self):
        return self._described({"type": "object", "additionalProperties": self.value.schema()})


@dataclass(frozen=True)
class Anything(Rule):
    """Any JSON object (free-form statistics)."""

    description: str = ""

    def check(self, value, path=""):
        if not isinstance(value, Mapping):
            raise Invalid(path, f"expected an object, got {type(value).__name__}")
        return dict(value)

    def schema(self):
        return self._described({"type": "object"})


@dataclass(frozen=True)
class Raw(Rule):
    """Any JSON value, left to the class it is given to (which checks it itself)."""

    description: str = ""

    def check(self, value, path=""):
        return value

    def schema(self):
        return self._described({})


@dataclass(frozen=True)
class Field:
    """A field of an :class:`Object`: its rule, whether it is required, and its default."""

    rule: Rule
    required: bool = True
    default: Any = None


@dataclass(frozen=True)
class Object(Rule):
    """An object with the declared ``fields`` and no other key.

    ``unknown``: how an unknown key is reported: ``"keys"`` (at the object: "unknown
    key(s) [...]") or a noun (at the key: "parameters.gravity: unknown parameter").
    ``checks``: functions of the checked dict that raise :class:`Invalid` (rules across
    fields, such as unique labels). Optional fields absent from the input take their
    ``default`` unless it is None.
    """

    fields: Mapping[str, Field]
    unknown: str = "keys"
    checks: tuple[Callable[[dict], None], ...] = ()
    description: str = ""
    title: str = ""

    def check(self, value, path=""):
        if not isinstance(value, Mapping):
            raise Invalid(path or "top level", f"expected an object, got {type(value).__name__}")
        where = path or "top level"
        missing = sorted(k for k, f in self.fields.items() if f.required and k not in value)
        extra = sorted(k for k in value if k not in self.fields)
        hint = _did_you_mean(extra, self.fields)
        if missing:  # an unknown key next to a missing one is most often its misspelling: name both
            unknown = f"; unknown key(s) {extra}{hint}" if extra else ""
            raise Invalid(where, f"missing field(s) {missing}{unknown}")
        if extra and self.unknown == "keys":
            raise Invalid(where, f"unknown key(s) {extra}{hint}; expected {sorted(self.fields)}")
        if extra:
            raise Invalid(_join(path, extra[0]), f"unknown {self.unknown}{hint}; expected one of {sorted(self.fields)}")
        out = {}
        for key, f in self.fields.items():
            if key in value:
                out[key] = f.rule.check(value[key], _join(path, key))
            elif f.default is not None:
                out[key] = f.default
        for check in self.checks:
            try:
                check(out)
            except Invalid as exc:
                raise Invalid(_join(path, exc.path) if exc.path else path, exc.what) from None
        return out

    def schema(self):
        out = {
            "type": "object",
            "properties": {k: f.rule.schema() for k, f in self.fields.items()},
            "required": [k for k, f in self.fields.items() if f.required],
            "additionalProperties": False,
        }
        if self.title:
            out = {"title": self.title, **out}
        return self._described(out)


@dataclass(frozen=True)
class Document:
    """A versioned JSON document: ``{"format": name, "version": version, ...body}``.

    Attributes:
        name: the value of the ``format`` field. version: the ``version`` it must have.
        body: the :class:`Object` rule of the other fields. error: the format's exception
            (a ``ValueError`` subclass), raised as ``error("<source>: <path>: <what>")``.
    """

    name: str
    version: int
    body: Object
    error: type[Exception]
    description: str = ""
    _rule: Object = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        header = {"format": Field(Const(self.name)), "version": Field(Const(self.version))}
        rule = Object({**header, **self.body.fields}, self.body.unknown, self.body.checks, title=self.name)
        object.__setattr__(self, "_rule", rule)

    def check(self, doc: Any, source: str = "") -> dict:
        """The checked document (numbers as floats, vectors as tuples, arrays as arrays)."""
        try:
            return self._rule.check(doc)
        except Invalid as exc:
            raise self.error(f"{source}: {exc}" if source else str(exc)) from None

    @property
    def rule(self) -> Object:
        """The whole document's rule (header included), to nest it in another format."""
        return self._rule

    def header(self) -> dict:
        return {"format": self.name, "version": self.version}

    def read(self, path: str | os.PathLike) -> dict:
        """Read and check the document in ``path`` (errors name the file and the field)."""
        return self.check(read_json(path, self.error), str(path))

    def write(self, path: str | os.PathLike, doc: dict, indent: int | None = None) -> os.PathLike:
        """Write ``doc`` as JSON, atomically, its header (``format``, ``version``) first."""
        import json

        return write_text_atomic(path, json.dumps({**self.header(), **doc}, indent=indent) + "\n")

    def schema(self) -> dict:
        """The JSON Schema (draft 2020-12) of the format."""
        out = {"$schema": "https://json-schema.org/draft/2020-12/schema", **self._rule.schema()}
        if self.description:
            out["description"] = self.description
        return out


def check_value(rule: Rule, value: Any, error: type[Exception], what: str, path: str = "") -> Any:
    """``rule.check(value, path)`` for a value built in code; ``error("<what>: <path>: ...")``."""
    try:
        return rule.check(value, path)
    except Invalid as exc:
        raise error(f"{what}: {exc}") from None


def check_fields(obj: Any, rules: Mapping[str, Rule], error: type[Exception], what: str) -> None:
    """Check the attributes of an options dataclass ``obj`` named by ``rules`` (one rule
    each) and store their normalised values (integers as ``int``); ``error("<what>:
    <name>: expected ..., got ...")`` on the first that breaks its rule."""
    for name, rule in rules.items():
        object.__setattr__(obj, name, check_value(rule, getattr(obj, name), error, what, name))


def unique(key: str, label: str) -> Callable[[dict], None]:
    """A cross-field check: the ``label`` of every item of list ``key`` is unique."""

    def check(doc: dict) -> None:
        labels = [item[label] for item in doc.get(key, ())]
        if len(set(labels)) != len(labels):
            dup = sorted({x for x in labels if labels.count(x) > 1})
            raise Invalid(key, f"{label}s must be unique, repeated: {dup}")

    return check


__all__ = [
    "Anything",
    "Array",
    "Boolean",
    "Choice",
    "Const",
    "Document",
    "Field",
    "Invalid",
    "ListOf",
    "MapOf",
    "Nullable",
    "Number",
    "Object",
    "Raw",
    "Rule",
    "String",
    "Vector",
    "check_fields",
    "check_value",
    "unique",
]
