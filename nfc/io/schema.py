"""Pydantic models of YAML files, and their errors as one line at the YAML node.

Implemented here:

* :class:`Model`, the base of every file model: frozen, unknown keys refused
  (``extra="forbid"``, and before that a check whose message lists the keys
  that are allowed).
* Field types that take YAML's values as written and nothing else:
  :data:`Number` (an int or float, finite, never a bool or text) and
  :func:`number` with bounds, :data:`Integer` and :func:`integer` (a whole
  number, ``3`` or ``3.0``), :func:`vector` (a list of a fixed length).
* :func:`invalid`, the error a validator raises, optionally at a key or item
  below the value it checks (``at``), so that the message points at its line.
* :func:`validate`: ``model.model_validate(data)`` for data from
  :func:`nfc.io.yamlio.load_yaml`, turning the first pydantic error into the
  reader's error class with one line ``file:line: <message>``.  The line is
  the one of the offending key or item (of the enclosing mapping for a missing
  key); the message names the key by its dotted path from the top of the file
  (``'faults[0].scale'``, ``'initial.vt_mps'``), the offending value and, for
  a choice, the valid choices.  The error carries ``source``, ``line`` and
  ``key`` (the dotted path).
"""
from __future__ import annotations

import numbers
import re
from collections.abc import Mapping
from typing import Annotated, Any, TypeVar

from pydantic import (BaseModel, BeforeValidator, ConfigDict, Field, ValidationError,
                      model_validator)
from pydantic_core import PydanticCustomError

from .yamlio import ErrorClass, Located, LocatedDict, LocatedList, format_value, located

M = TypeVar("M", bound=BaseModel)


def invalid(message: str, *at: str | int) -> PydanticCustomError:
    """The error a validator raises: ``message`` completes the sentence that starts
    with the key's name ("must ..."); ``at`` are keys / indices below the value
    checked that locate the problem (e.g. the point that is out of order)."""
    return PydanticCustomError("nfc_invalid", message, {"at": at})


class Model(BaseModel):
    """Base of the file models: frozen, and every key must be one of the fields."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    @model_validator(mode="before")
    @classmethod
    def _known_keys(cls, data: Any) -> Any:
        if isinstance(data, Mapping):
            allowed = {field.alias or name for name, field in cls.model_fields.items()}
            for key in data:
                if key not in allowed:
                    raise PydanticCustomError("nfc_unknown_key", "unknown key",
                                              {"at": (key,), "expected": sorted(allowed)})
        return data


def _real(value: Any) -> Any:
    """A real number of any type (numpy's too) as a float; anything else as given."""
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        return float(value)
    return value


def _whole(value: Any) -> Any:
    """A whole number of any type as an int: 3.0 -> 3 (a sweep's values are floats)."""
    value = _real(value)
    return int(value) if isinstance(value, float) and value.is_integer() else value


def number(**bounds: float) -> Any:
    """A finite number (int or float of any type; not a bool, not text) with bounds
    ``gt``, ``ge``, ``lt``, ``le``."""
    return Annotated[float, BeforeValidator(_real), Field(strict=True, allow_inf_nan=False,
                                                          **bounds)]


def integer(**bounds: float) -> Any:
    """A whole number, written ``3`` or ``3.0`` (not a bool, not text), with bounds."""
    return Annotated[int, BeforeValidator(_whole), Field(strict=True, **bounds)]


#: Any finite number.
Number = number()
#: Any whole number.
Integer = integer()


def vector(length: int, item: Any = Number) -> Any:
    """A list of exactly ``length`` items of type ``item`` (a tuple once read)."""
    return Annotated[tuple[item, ...], Field(min_length=length, max_length=length)]


# --------------------------------------------------------------------------
# Errors at their line


def _dotted(path: list[str | int]) -> str:
    text = ""
    for part in path:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else part)
    return text


def _locate(data: Located, loc: tuple) -> tuple[list, str, int, bool]:
    """(path of keys present, source, line, whether the last part of ``loc`` is absent).

    A part of ``loc`` that is the ``type`` of the mapping it indexes is the tag
    of a discriminated union, not a key: it is skipped.
    """
    node: Any = data
    path: list[str | int] = []
    source, line = data.source, data.line
    for part in loc:
        if isinstance(node, LocatedDict) and isinstance(part, str):
            if part not in node:
                if part == node.get("type"):
                    continue
                path.append(part)
                return path, node.source, node.line, True
            source, line = node.source, node.line_of(part)
        elif isinstance(node, LocatedList) and isinstance(part, int) and part < len(node):
            source, line = node.source, node.line_of(part)
        else:
            break
        path.append(part)
        node = node[part]
    return path, source, line, False


_PROBLEMS = {
    "float_type": "must be a finite number", "float_parsing": "must be a finite number",
    "finite_number": "must be a finite number", "int_type": "must be an integer",
    "int_parsing": "must be an integer", "int_from_float": "must be an integer",
    "string_type": "must be a string", "bool_type": "must be true or false",
    "bool_parsing": "must be true or false", "model_type": "must be a mapping of keys",
    "model_attributes_type": "must be a mapping of keys", "dict_type": "must be a mapping of keys",
    "tuple_type": "must be a list", "list_type": "must be a list",
}
_QUOTED = re.compile(r"'(.*?)'")
_BOUNDS = {"greater_than": (">", "gt"), "greater_than_equal": (">=", "ge"),
           "less_than": ("<", "lt"), "less_than_equal": ("<=", "le")}


def _items(count: int) -> str:
    return f"{count} item{'s' if count != 1 else ''}"


def _problem(kind: str, ctx: dict, msg: str) -> str:
    """The predicate of the message ("must be > 0") for the error type ``kind``."""
    if kind in _PROBLEMS:
        return _PROBLEMS[kind]
    if kind in _BOUNDS:
        relation, name = _BOUNDS[kind]
        return f"must be {relation} {ctx[name]:g}"
    if kind == "too_short":
        return f"must have at least {_items(ctx['min_length'])}"
    if kind == "too_long":
        return f"must have at most {_items(ctx['max_length'])}"
    if kind in ("literal_error", "union_tag_invalid"):
        expected = ctx.get("expected") or ctx.get("expected_tags")
        return f"must be one of: {', '.join(_QUOTED.findall(expected))};"
    return msg.removeprefix("Value error, ")


def validate(model: type[M], data: LocatedDict, error: ErrorClass, context: str) -> M:
    """``model`` validated from ``data``; the first problem raises ``error`` with one
    line at its YAML node (module docstring).  ``context`` names the top level
    in messages about its keys, e.g. ``"scenario"``."""
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise located_error(exc.errors(include_url=False)[0], data, error, context) from None


def located_error(err: Mapping, data: LocatedDict, error: ErrorClass, context: str):
    """The ``error`` of one pydantic error dict ``err`` about ``data``."""
    kind, ctx = err["type"], err.get("ctx") or {}
    loc = tuple(err["loc"]) + tuple(ctx.get("at", ()))
    if kind == "union_tag_invalid":
        loc += ("type",)
    path, source, line, absent = _locate(data, loc)
    if kind == "union_tag_not_found":
        path.append("type")
    key = _dotted(path)
    if kind in ("missing", "union_tag_not_found"):
        parent = _dotted(path[:-1]) or context
        return located(error, source, line, f"missing key {path[-1]!r} in {parent}", key)
    if kind == "nfc_unknown_key":
        parent = _dotted(path[:-1]) or context
        return located(error, source, line, f"unknown key {path[-1]!r} in {parent} (expected "
                                            f"one of: {', '.join(ctx['expected'])})", key)
    problem = _problem(kind, ctx, err["msg"])
    if kind == "value_error":
        return located(error, source, line, f"{key}: {problem}" if key else problem, key)
    if kind != "nfc_invalid" and not absent:
        separator = " " if problem.endswith(";") else ", "
        problem += f"{separator}got {format_value(ctx.get('tag', err.get('input')))}"
    return located(error, source, line, f"{key!r} {problem}" if key else problem, key)
