"""Strict YAML configuration loading that puts file and line in every message.

Implemented here:

* :func:`load_yaml` reads a YAML file with PyYAML's *safe* loader.  Every
  mapping becomes a :class:`LocatedDict` and every sequence a
  :class:`LocatedList`; both remember their file, their own 1-based line and
  the line of each key or item.  Scalars stay plain ``int``, ``float``,
  ``str``, ``bool`` or ``None``.  Rejected: duplicate keys (the message gives
  both lines), non-string keys, merge keys (``<<``), any other value type
  (dates, binary, sets, ...), YAML syntax errors, text that is not UTF-8, an
  empty file and a top level that is not a mapping.  Exponent floats without a
  dot or exponent sign (``1e-3``, ``2.5e3``), which YAML 1.1 reads as strings,
  are read as floats.
* :func:`where` formats ``"file:line"`` of a node, key or item.
* :func:`check_keys` rejects unknown keys and reports missing required ones.
* Typed getters :func:`get_number`, :func:`get_integer`, :func:`get_positive_number`,
  :func:`get_string`, :func:`get_boolean`, :func:`get_mapping`,
  :func:`get_list` and :func:`get_interval`, with optional bounds, choices,
  lengths and defaults.  They read a key of a mapping or an index of a list.
* :class:`Validator` binds all of the above to one error class, so a config
  reader writes ``v.number(doc, "alt_m", minimum=0)``.

Every error message is one line that starts with ``file:line:`` and names the
key and the offending value.  The error class is a parameter (default
:class:`~nfc.errors.ConfigError`) so that each config reader raises its own
subclass, e.g. the scenario reader raises :class:`~nfc.errors.ScenarioError`.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

from nfc.errors import ConfigError

ErrorClass = type[ConfigError]
Key = str | int

_MISSING: Any = object()  # sentinel: "no default given", distinct from None
_MAX_SHOWN_CHARS = 60  # keeps messages with a long offending value on one line
_MERGE_TAG = "tag:yaml.org,2002:merge"

# YAML 1.1 (PyYAML) needs a dot and a signed exponent ("1.0e-3"); physical
# values are often written "1e-3", which would otherwise load as a string.
_EXPONENT_FLOAT = re.compile(
    r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9][0-9_]*)[eE][-+]?[0-9]+$"
)


class LocatedDict(dict):
    """A YAML mapping that remembers its file, its line and each key's line."""

    def __init__(self, source: str, line: int):
        super().__init__()
        self.source = source
        self.line = line
        self.key_lines: dict[str, int] = {}

    def line_of(self, key: str) -> int:
        """Line of ``key``; the mapping's own line if the key is absent."""
        return self.key_lines.get(key, self.line)


class LocatedList(list):
    """A YAML sequence that remembers its file, its line and each item's line."""

    def __init__(self, source: str, line: int):
        super().__init__()
        self.source = source
        self.line = line
        self.item_lines: list[int] = []

    def line_of(self, index: int) -> int:
        """Line of item ``index``; the list's own line if there is no such item."""
        if 0 <= index < len(self.item_lines):
            return self.item_lines[index]
        return self.line


Located = LocatedDict | LocatedList
_PLAIN_TYPES = (LocatedDict, LocatedList, str, int, float, bool, type(None))


# --------------------------------------------------------------------------
# Loading


class _Loader(yaml.SafeLoader):
    """Safe loader that builds Located containers; one instance per file."""

    def __init__(self, text: str, source: str, error: ErrorClass):
        super().__init__(text)
        self.source = source
        self.error = error

    def fail(self, node: yaml.Node, message: str) -> ConfigError:
        """The error to raise for ``node``, located at its line."""
        return self.error(f"{self.source}:{_line(node)}: {message}")


def _line(node: yaml.Node) -> int:
    return node.start_mark.line + 1


def _construct_plain(loader: _Loader, node: yaml.Node) -> Any:
    value = loader.construct_object(node, deep=True)
    if not isinstance(value, _PLAIN_TYPES):
        raise loader.fail(
            node,
            f"unsupported YAML value {format_value(value)} of type "
            f"{type(value).__name__} (quote it if it is text)",
        )
    return value


def _construct_key(loader: _Loader, node: yaml.Node) -> str:
    if node.tag == _MERGE_TAG:
        raise loader.fail(node, "merge keys ('<<') are not supported")
    key = loader.construct_object(node, deep=True)
    if not isinstance(key, str):
        raise loader.fail(node, f"key {format_value(key)} is not a string (quote it)")
    return key


def _construct_mapping(loader: _Loader, node: yaml.MappingNode) -> LocatedDict:
    mapping = LocatedDict(loader.source, _line(node))
    for key_node, value_node in node.value:
        key = _construct_key(loader, key_node)
        if key in mapping:
            raise loader.fail(
                key_node,
                f"duplicate key {key!r} (first defined at line {mapping.line_of(key)})",
            )
        mapping.key_lines[key] = _line(key_node)
        mapping[key] = _construct_plain(loader, value_node)
    return mapping


def _construct_sequence(loader: _Loader, node: yaml.SequenceNode) -> LocatedList:
    items = LocatedList(loader.source, _line(node))
    for item_node in node.value:
        items.item_lines.append(_line(item_node))
        items.append(_construct_plain(loader, item_node))
    return items


_Loader.add_constructor("tag:yaml.org,2002:map", _construct_mapping)
_Loader.add_constructor("tag:yaml.org,2002:seq", _construct_sequence)
_Loader.add_implicit_resolver("tag:yaml.org,2002:float", _EXPONENT_FLOAT, list("-+.0123456789"))


def _read_text(source: str, error: ErrorClass) -> str:
    try:
        data = Path(source).read_bytes()
    except OSError as exc:
        raise error(f"{source}: cannot read file: {exc.strerror}") from exc
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise error(f"{source}:{line}: file is not UTF-8 text") from exc


def _yaml_error_message(source: str, text: str, exc: yaml.YAMLError) -> str:
    if isinstance(exc, yaml.reader.ReaderError):
        line = text.count("\n", 0, exc.position) + 1
        return f"{source}:{line}: invalid YAML: character {exc.character:#x}: {exc.reason}"
    if isinstance(exc, yaml.MarkedYAMLError):
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark else 1
        detail = "; ".join(part for part in (exc.context, exc.problem) if part)
        return f"{source}:{line}: invalid YAML: {' '.join(detail.split())}"
    return f"{source}:1: invalid YAML: {' '.join(str(exc).split())}"


def load_yaml(path: str | os.PathLike[str], error: ErrorClass = ConfigError) -> LocatedDict:
    """Load the YAML file ``path`` whose top level must be a mapping.

    Messages name the file as ``str(path)``, as the caller spelled it.
    Raises ``error`` (a :class:`ConfigError` class) on any problem listed in
    the module docstring.
    """
    source = str(path)
    text = _read_text(source, error)
    try:
        loader = _Loader(text, source, error)
    except yaml.YAMLError as exc:  # the reader rejects bad characters at once
        raise error(_yaml_error_message(source, text, exc)) from exc
    try:
        node = loader.get_single_node()
        if node is None:
            raise error(f"{source}:1: file is empty, expected a mapping of keys")
        data = loader.construct_document(node)
    except yaml.YAMLError as exc:
        raise error(_yaml_error_message(source, text, exc)) from exc
    finally:
        loader.dispose()
    if not isinstance(data, LocatedDict):
        raise error(
            f"{source}:{_line(node)}: the top level must be a mapping of keys, "
            f"got {format_value(data)}"
        )
    return data


class FileLocations:
    """Mixin of a parsed file's dataclass with ``source``, ``line`` (of its top
    mapping) and ``key_lines`` (of each top-level key)."""

    def where(self, key: str) -> str:
        """``"file:line"`` of top-level ``key`` (of the file's start if the key is absent)."""
        return f"{self.source}:{self.key_lines.get(key, self.line)}"


# --------------------------------------------------------------------------
# Messages and key checks


def where(node: Located, key: Key | None = None) -> str:
    """``"file:line"`` of ``node`` itself, or of its key / item ``key``.

    An absent key or item gives the line of ``node``.
    """
    line = node.line if key is None else node.line_of(key)  # type: ignore[arg-type]
    return f"{node.source}:{line}"


def format_value(value: object) -> str:
    """A short one-line rendering of a config value for error messages."""
    if value is None:
        text = "null"
    elif isinstance(value, bool):
        text = "true" if value else "false"
    else:
        text = repr(value)
    if len(text) > _MAX_SHOWN_CHARS:
        return text[: _MAX_SHOWN_CHARS - 3] + "..."
    return text


def check_keys(
    mapping: LocatedDict,
    *,
    required: Sequence[str] = (),
    optional: Sequence[str] = (),
    context: str,
    error: ErrorClass = ConfigError,
) -> None:
    """Raise ``error`` for the first unknown key of ``mapping`` or for missing required keys.

    ``context`` names the mapping in messages, e.g. ``"scenario"`` or
    ``"initial"``.
    """
    allowed = set(required) | set(optional)
    for key in mapping:
        if key not in allowed:
            raise error(
                f"{where(mapping, key)}: unknown key {key!r} in {context} "
                f"(expected one of: {', '.join(sorted(allowed))})"
            )
    missing = sorted(key for key in required if key not in mapping)  # sets have no order
    if missing:
        plural = "s" if len(missing) > 1 else ""
        names = ", ".join(repr(key) for key in missing)
        raise error(f"{where(mapping)}: missing key{plural} {names} in {context}")


# --------------------------------------------------------------------------
# Typed getters


def is_number(value: object) -> bool:
    """True for an ``int`` or ``float`` that is not a ``bool``."""
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _present(node: Located, key: Key) -> bool:
    if isinstance(node, Mapping):  # also a plain ``default={}`` mapping
        return key in node
    return isinstance(key, int) and 0 <= key < len(node)


def _label(key: Key, name: str | None) -> str:
    if name is not None:
        return name
    return repr(key) if isinstance(key, str) else f"item {key + 1}"


def _fail(
    node: Located, key: Key, name: str | None, problem: str, error: ErrorClass
) -> ConfigError:
    return error(f"{where(node, key)}: {_label(key, name)} {problem}")


def _value(node: Located, key: Key, name: str | None, error: ErrorClass) -> Any:
    if not _present(node, key):
        raise _fail(node, key, name, "is missing", error)
    return node[key]  # type: ignore[index]


def get_number(
    node: Located,
    key: Key,
    *,
    minimum: float | None = None,
    maximum: float | None = None,
    exclusive: bool = False,
    default: Any = _MISSING,
    name: str | None = None,
    error: ErrorClass = ConfigError,
) -> float:
    """The finite number (int or float, not bool) at ``key``, as a float.

    ``minimum`` and ``maximum`` are inclusive bounds, exclusive ones if
    ``exclusive``.  If ``key`` is absent ``default`` is returned as given;
    without a default the key is required.  ``name`` replaces the key in
    messages (e.g. ``"time of point 2"``).
    """
    if default is not _MISSING and not _present(node, key):
        return default
    value = _value(node, key, name, error)
    shown = format_value(value)
    if not is_number(value) or not math.isfinite(value):
        raise _fail(node, key, name, f"must be a finite number, got {shown}", error)
    if minimum is not None and (value <= minimum if exclusive else value < minimum):
        relation = ">" if exclusive else ">="
        raise _fail(node, key, name, f"must be {relation} {minimum:g}, got {shown}", error)
    if maximum is not None and (value >= maximum if exclusive else value > maximum):
        relation = "<" if exclusive else "<="
        raise _fail(node, key, name, f"must be {relation} {maximum:g}, got {shown}", error)
    return float(value)


def get_integer(
    node: Located,
    key: Key,
    *,
    minimum: float | None = None,
    maximum: float | None = None,
    default: Any = _MISSING,
    name: str | None = None,
    error: ErrorClass = ConfigError,
) -> int:
    """Like :func:`get_number` but the number must be whole (``3`` or ``3.0``)."""
    if default is not _MISSING and not _present(node, key):
        return default
    value = get_number(node, key, minimum=minimum, maximum=maximum, name=name, error=error)
    if not value.is_integer():
        raise _fail(node, key, name, f"must be an integer, got {format_value(node[key])}", error)
    return int(value)


def get_positive_number(
    node: Located,
    key: Key,
    *,
    maximum: float | None = None,
    default: Any = _MISSING,
    name: str | None = None,
    error: ErrorClass = ConfigError,
) -> float:
    """Like :func:`get_number` but the number must be > 0."""
    if default is not _MISSING and not _present(node, key):
        return default
    number = get_number(node, key, maximum=maximum, name=name, error=error)
    if number <= 0:
        shown = format_value(node[key])  # type: ignore[index]
        raise _fail(node, key, name, f"must be > 0, got {shown}", error)
    return number


def get_string(
    node: Located,
    key: Key,
    *,
    choices: Sequence[str] | None = None,
    default: Any = _MISSING,
    name: str | None = None,
    error: ErrorClass = ConfigError,
) -> str:
    """The string at ``key``; if ``choices`` is given it must be one of them."""
    if default is not _MISSING and not _present(node, key):
        return default
    value = _value(node, key, name, error)
    if not isinstance(value, str):
        raise _fail(node, key, name, f"must be a string, got {format_value(value)}", error)
    if choices is not None and value not in choices:
        expected = ", ".join(choices)
        problem = f"must be one of: {expected}; got {format_value(value)}"
        raise _fail(node, key, name, problem, error)
    return value


def get_boolean(
    node: Located,
    key: Key,
    *,
    default: Any = _MISSING,
    name: str | None = None,
    error: ErrorClass = ConfigError,
) -> bool:
    """The boolean (YAML ``true`` / ``false``) at ``key``."""
    if default is not _MISSING and not _present(node, key):
        return default
    value = _value(node, key, name, error)
    if not isinstance(value, bool):
        raise _fail(node, key, name, f"must be true or false, got {format_value(value)}", error)
    return value


def get_mapping(
    node: Located,
    key: Key,
    *,
    default: Any = _MISSING,
    name: str | None = None,
    error: ErrorClass = ConfigError,
) -> LocatedDict:
    """The mapping at ``key``."""
    if default is not _MISSING and not _present(node, key):
        return default
    value = _value(node, key, name, error)
    if not isinstance(value, LocatedDict):
        raise _fail(node, key, name, f"must be a mapping of keys, got {format_value(value)}", error)
    return value


def _length_problem(length: int, min_items: int | None, max_items: int | None) -> str | None:
    if min_items is not None and min_items == max_items and length != min_items:
        return f"must be a list of exactly {min_items} item{'s' if min_items != 1 else ''}"
    if min_items is not None and length < min_items:
        return f"must have at least {min_items} item{'s' if min_items != 1 else ''}"
    if max_items is not None and length > max_items:
        return f"must have at most {max_items} item{'s' if max_items != 1 else ''}"
    return None


def get_list(
    node: Located,
    key: Key,
    *,
    min_items: int | None = None,
    max_items: int | None = None,
    default: Any = _MISSING,
    name: str | None = None,
    error: ErrorClass = ConfigError,
) -> LocatedList:
    """The list at ``key``, with ``min_items`` <= length <= ``max_items`` if given."""
    if default is not _MISSING and not _present(node, key):
        return default
    value = _value(node, key, name, error)
    if not isinstance(value, LocatedList):
        raise _fail(node, key, name, f"must be a list, got {format_value(value)}", error)
    problem = _length_problem(len(value), min_items, max_items)
    if problem is not None:
        raise _fail(node, key, name, f"{problem}, got {format_value(value)}", error)
    return value


def get_interval(
    node: Located,
    key: Key,
    *,
    default: Any = _MISSING,
    name: str | None = None,
    error: ErrorClass = ConfigError,
) -> tuple[float, float]:
    """The interval ``[low, high]`` at ``key``: two finite numbers with low < high."""
    if default is not _MISSING and not _present(node, key):
        return default
    label = _label(key, name)
    pair = get_list(node, key, min_items=2, max_items=2, name=f"{label} [low, high]", error=error)
    low = get_number(pair, 0, name=f"low end of {label}", error=error)
    high = get_number(pair, 1, name=f"high end of {label}", error=error)
    if low >= high:
        raise _fail(node, key, name, f"must have low < high, got {format_value(pair)}", error)
    return low, high


class Validator:
    """The checks and typed getters of this module, raising one error class.

    Each method takes the same arguments as the function it names, without
    ``error``: :meth:`number` is :func:`get_number`, :meth:`choice` is
    :func:`get_string` with ``choices``, and so on.
    """

    def __init__(self, error: ErrorClass = ConfigError):
        self.error = error

    def where(self, node: Located, key: Key | None = None) -> str:
        """See :func:`where`."""
        return where(node, key)

    def check_keys(self, mapping: LocatedDict, **options: Any) -> None:
        """See :func:`check_keys`."""
        check_keys(mapping, error=self.error, **options)

    def number(self, node: Located, key: Key, **options: Any) -> float:
        """See :func:`get_number`."""
        return get_number(node, key, error=self.error, **options)

    def integer(self, node: Located, key: Key, **options: Any) -> int:
        """See :func:`get_integer`."""
        return get_integer(node, key, error=self.error, **options)

    def positive_number(self, node: Located, key: Key, **options: Any) -> float:
        """See :func:`get_positive_number`."""
        return get_positive_number(node, key, error=self.error, **options)

    def string(self, node: Located, key: Key, **options: Any) -> str:
        """See :func:`get_string`."""
        return get_string(node, key, error=self.error, **options)

    def choice(self, node: Located, key: Key, choices: Sequence[str], **options: Any) -> str:
        """The string at ``key``, one of ``choices``; see :func:`get_string`."""
        return get_string(node, key, choices=choices, error=self.error, **options)

    def boolean(self, node: Located, key: Key, **options: Any) -> bool:
        """See :func:`get_boolean`."""
        return get_boolean(node, key, error=self.error, **options)

    def mapping(self, node: Located, key: Key, **options: Any) -> LocatedDict:
        """See :func:`get_mapping`."""
        return get_mapping(node, key, error=self.error, **options)

    def list(self, node: Located, key: Key, **options: Any) -> LocatedList:
        """See :func:`get_list`."""
        return get_list(node, key, error=self.error, **options)

    def interval(self, node: Located, key: Key, **options: Any) -> tuple[float, float]:
        """See :func:`get_interval`."""
        return get_interval(node, key, error=self.error, **options)
