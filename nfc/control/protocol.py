"""The controller protocol: what a run asks of a controller, built-in or the user's.

A controller is any object with the members of :class:`ControllerProtocol`
(structural typing: subclassing nothing is needed).
:func:`nfc.campaign.runner.run_scenario` drives it:

1. **construction** -- ``Class(design, settings)`` (:mod:`nfc.control.plugins`):
   ``design`` is the :class:`~nfc.control.design.ProportionalDesign` at the
   design point (A, B over the error states
   ``[alpha, beta, mu_dot, alpha', beta']`` and the surfaces, the LQR gain
   K_p, the Lyapunov P), ``settings`` the run's
   :class:`~nfc.control.settings.ControllerSettings` (the defaults under the
   scenario's ``controller:`` block).  A controller may ignore both.
2. ``start(reference, u0, columns)`` -- once per run, after the trim and before
   frame 0: ``reference`` is the run's :class:`Reference` (the commanded
   tracked values and their rates for every frame, the trimmed values,
   ``dt_s``, the surfaces' stops), ``u0`` the trimmed surface deflections (3,) [deg] in the order
   :data:`SURFACES`, ``columns`` the names of the plant's output row (see
   ``y`` below; e.g. ``columns.index("alpha_deg")``).  A run may start a
   controller again: ``start`` resets it.
3. ``command(k, y)`` -- every frame ``k = 0 .. n-1`` (frame 0 is the trimmed
   state at t = 0): ``y`` is the plant's output row at frame ``k``, a float
   array named by ``columns`` (read it during the call, do not keep it).  It
   returns the three surface commands [deg], absolute (not offsets from
   ``u0``), in the order :data:`SURFACES`, indexable as ``u[0], u[1], u[2]``
   (it may return the same array every frame).  The aircraft's actuators
   then apply their position and rate limits.
4. ``extra`` -- after every ``command`` (and from ``start`` on): the values of
   the controller's own log columns ``extra_columns`` for that frame, a
   sequence of ``len(extra_columns)`` floats appended to the row of
   ``timeseries.csv``.  ``extra_columns = ()`` logs nothing (``extra`` is then
   empty, e.g. ``()``).  The names must not repeat a column of the run.
5. ``summary()`` -- once, after the run: a dict of JSON values added to
   ``summary.json`` (:mod:`nfc.campaign.metrics`); ``neurons_final`` is
   optional (a controller without a network leaves it out, and so does its
   ``summary.json``), any other key must not be one of the run's metrics.
6. ``name`` -- a short name, the ``controller`` of ``summary.json``.

:func:`check_controller` checks an object's members once, before it flies.

The boundary (issue 35).  A user's controller is the user's code; every call
into it is guarded (:func:`plugin_call`) and what it returns is checked, so that
no plug-in can end nfc with a traceback or make it report success having done
nothing:

* anything a call raises -- ``SystemExit`` (``sys.exit()``) and every other
  ``BaseException`` -- is a :class:`~nfc.errors.ControllerError` naming the
  controller, the call and the frame (exit code 2); ``KeyboardInterrupt`` stays
  an interrupt (Ctrl-C, exit code 130);
* the command must be 3 finite numbers, shape (3,) (:func:`check_command`);
* the summary must be a dict of JSON values (:func:`validate_summary`, pydantic:
  text keys, at most :data:`MAX_SUMMARY_KEYS` of them, values nested at most
  :data:`MAX_SUMMARY_DEPTH` deep, integers within 64 bits), ``neurons_final`` an
  integer from 0 to :data:`MAX_NEURONS`, no key of :data:`RESERVED_SUMMARY_KEYS`;
  NumPy scalars and arrays are taken as the numbers and lists they hold;
* it is handed a read-only :class:`Reference` and read-only output rows ``y``
  (:func:`read_only_reference`).

The package's own controllers (:func:`builtin`, exact classes only: a user's
subclass is checked) skip the per-frame check and the summary's validation:
they are nfc's code, tested, and their command arrays are checked by the tests;
checking them would cost every frame of every run.  Importing this module
imports neither JSBSim nor numba.
"""
from __future__ import annotations

import dataclasses
import inspect
import math
import re
import reprlib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Annotated, Protocol, Union

import numpy as np
from pydantic import (BaseModel, ConfigDict, Field, StrictBool, StrictFloat, StrictInt,
                      StrictStr, ValidationError)
from typing_extensions import TypeAliasType

from ..errors import ConfigError, ControllerError

#: Columns of :attr:`Reference.tracked` and :attr:`Reference.rates`, in order.
TRACKED = ("alpha_deg", "beta_deg", "mu_dot_dps")
#: Surface commands a controller returns, in order [deg].
SURFACES = ("elevator_deg", "aileron_deg", "rudder_deg")
#: The members every controller has (:class:`ControllerProtocol`).
MEMBERS = ("name", "extra_columns", "start", "command", "extra", "summary")
_METHODS = ("start", "command", "summary")


@dataclass(frozen=True)
class Reference:
    """Per-frame reference of a run (rows = frames, columns :data:`TRACKED`)."""

    tracked: np.ndarray  # (n, 3) commanded [alpha_deg, beta_deg, mu_dot_dps]
    rates: np.ndarray  # (n, 3) their time derivatives [deg/s, deg/s, deg/s^2]
    tracked0: np.ndarray  # (3,) the trimmed [alpha_deg, beta_deg, mu_dot_dps = 0] at t = 0
    dt_s: float  # frame time step [s]
    limits_deg: np.ndarray  # (3, 2) each surface's (lower, upper) stop [deg], SURFACES order
    rate_limits_dps: np.ndarray  # (3,) each surface's rate limit [deg/s] (inf: none)


def _or_inf(values) -> np.ndarray:
    """``values`` (3, or None) as floats, a None entry (or all) as inf: unbounded."""
    return np.array([np.inf if v is None else v for v in ([None] * 3 if values is None else values)], dtype=float)


def build_reference(tracked: np.ndarray, rates: np.ndarray, tracked0: np.ndarray,
                    dt_s: float, limits_deg=None, rate_limits_dps=None) -> Reference:
    """The :class:`Reference` of (n, 3) commands ``tracked``, their ``rates``, the
    trimmed ``tracked0``, the surfaces' stops ``limits_deg``, rate limits
    ``rate_limits_dps`` (default unbounded; a None entry: no rate limit), as contiguous
    copies."""
    limits = [(-np.inf, np.inf)] * 3 if limits_deg is None else limits_deg
    return Reference(np.ascontiguousarray(tracked, dtype=float),
                     np.ascontiguousarray(rates, dtype=float),
                     np.array(tracked0, dtype=float), float(dt_s),
                     np.array(limits, dtype=float).reshape(3, 2),
                     _or_inf(rate_limits_dps))


class ControllerProtocol(Protocol):
    """What a run asks of a controller (module docstring), for type checkers; at run
    time :func:`check_controller` checks it (``isinstance`` would run properties
    before the controller has started, on Python < 3.12)."""

    name: str
    extra_columns: tuple[str, ...]

    def start(self, reference: Reference, u0: np.ndarray, columns: tuple[str, ...]) -> None:
        """Prepare a run (once, after the trim, before frame 0)."""

    def command(self, k: int, y: np.ndarray) -> Sequence[float]:
        """The 3 absolute surface commands [deg] at frame ``k`` from the output row ``y``."""

    @property
    def extra(self) -> Sequence[float]:
        """The values of :attr:`extra_columns` at the last frame commanded."""

    def summary(self) -> dict:
        """Keys added to ``summary.json`` after the run."""


# ------------------------------------------------------------------ the boundary
#: Most keys of a controller's summary (each is a column of a sweep's table).
MAX_SUMMARY_KEYS = 1000
#: Deepest nesting of a summary's values (a list in a dict in ... ).
MAX_SUMMARY_DEPTH = 16
#: Longest text of a summary's value or key [characters].
MAX_SUMMARY_TEXT = 10_000
#: Largest ``neurons_final``.
MAX_NEURONS = 10**9
#: Keys a controller's summary may not have: ``summary.json``'s ``settings`` and the
#: columns of a sweep's table that are not metrics.
RESERVED_SUMMARY_KEYS = ("settings", "sample", "status", "error", "success")

_TRUSTED: set[type] = set()
_REPR = reprlib.Repr()
_REPR.maxstring = _REPR.maxother = 60
_REPR.maxlist = _REPR.maxtuple = _REPR.maxdict = 6


def builtin(cls: type) -> type:
    """Class decorator: ``cls`` is one of the package's own controllers (module
    docstring: they skip the per-frame check)."""
    _TRUSTED.add(cls)
    return cls


def is_builtin_controller(controller) -> bool:
    """Whether ``controller`` is an instance of one of the package's own controller
    classes (exactly: a subclass may change anything)."""
    return type(controller) in _TRUSTED


def shown(value) -> str:
    """A short text of ``value`` for a message, whatever its ``__repr__`` does."""
    try:  # without an object's address: the same text from every run
        return re.sub(r" at 0x[0-9a-fA-F]+>", ">", _REPR.repr(value))
    except KeyboardInterrupt:
        raise
    except BaseException:  # noqa: BLE001 - the user's __repr__
        return f"<{type(value).__name__}>"


def described(exc: BaseException) -> str:
    """``Type: message`` of the exception ``exc`` a user's code raised, whatever its
    ``__str__`` does; ``SystemExit(code) (sys.exit)`` for an exit."""
    if isinstance(exc, SystemExit):
        return f"SystemExit({shown(exc.code)}) (sys.exit; a controller must return, not exit)"
    try:
        text = str(exc)
    except KeyboardInterrupt:
        raise
    except BaseException:  # noqa: BLE001 - the user's __str__
        text = ""
    return type(exc).__name__ + (f": {text}" if text else "")


def raised(what: str, call: str, exc: BaseException) -> ControllerError:
    """The error of the call ``call`` of the controller ``what`` that raised ``exc``."""
    return ControllerError(f"{what}: {call} raised {described(exc)}")


def plugin_call(what: str, call: str, function: Callable, *args):
    """``function(*args)``, a call into the user's controller ``what`` (``call`` names
    it in a message): whatever it raises but KeyboardInterrupt is a ControllerError."""
    try:
        return function(*args)
    except KeyboardInterrupt:
        raise
    except BaseException as exc:  # noqa: BLE001 - SystemExit included: the user's code
        raise raised(what, call, exc) from exc


def check_command(u, what: str, k: int, t_s: float) -> np.ndarray:
    """The command ``u`` that ``command(k, y)`` returned at ``t_s``, as an array of 3
    finite numbers; else a ControllerError saying what it was."""
    call = f"command(k={k}, y) at t = {t_s:.2f} s"
    try:
        a = u if type(u) is np.ndarray else np.asarray(u)
    except KeyboardInterrupt:
        raise
    except BaseException as exc:  # noqa: BLE001 - e.g. a ragged list, an __array__ that raises
        raise ControllerError(f"{what}: {call} returned {shown(u)}, not 3 numbers "
                              f"({type(exc).__name__})") from exc
    if a.shape != (3,) or a.dtype.kind not in "iuf":
        raise ControllerError(f"{what}: {call} returned {shown(u)} (shape {a.shape}, "
                              f"{a.dtype}); it must return the 3 surface commands [deg], "
                              "elevator, aileron, rudder, as numbers")
    if not (math.isfinite(a[0]) and math.isfinite(a[1]) and math.isfinite(a[2])):
        raise ControllerError(f"{what}: {call} returned a command that is not finite: "
                              f"{shown(a.tolist())}")
    return a


_Int64 = Annotated[StrictInt, Field(ge=-2**63, le=2**63 - 1)]
_Text = Annotated[StrictStr, Field(max_length=MAX_SUMMARY_TEXT)]
_Key = Annotated[StrictStr, Field(min_length=1, max_length=200)]
#: A JSON value: null, true/false, a 64-bit integer, a number, text, lists and objects.
JsonData = TypeAliasType("JsonData", Union[None, StrictBool, _Int64, StrictFloat, _Text,
                                           list["JsonData"], dict[_Key, "JsonData"]])
_JSON_KINDS = "null, true or false, a number, text, or a list or object of them"


class ControllerSummary(BaseModel):
    """What a controller's ``summary()`` may return: ``neurons_final`` (the one key of
    the protocol, optional: left out of the validated summary when not given) and JSON
    values under other text keys."""

    model_config = ConfigDict(extra="allow", strict=True)
    __pydantic_extra__: dict[_Key, JsonData]

    neurons_final: Annotated[StrictInt, Field(ge=0, le=MAX_NEURONS)] = 0


def _plain(value, depth: int = 0):
    """``value`` with NumPy scalars and arrays and tuples as Python numbers and lists
    (iteratively bounded: deeper than :data:`MAX_SUMMARY_DEPTH` is a ValueError, as is
    a value that contains itself)."""
    if depth > MAX_SUMMARY_DEPTH:
        raise ValueError(f"its values are nested deeper than {MAX_SUMMARY_DEPTH} levels (or "
                         "contain themselves)")
    if isinstance(value, np.ndarray):
        value = value.tolist()
    elif isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (list, tuple)):
        return [_plain(v, depth + 1) for v in value]
    if isinstance(value, dict):
        return {k: _plain(v, depth + 1) for k, v in value.items()}
    return value


def validate_summary(summary, what: str) -> dict:
    """The summary a user's controller returned, checked (module docstring): a dict
    of JSON values; else a ControllerError naming the key and the value."""
    call = f"{what}: summary()"
    if not isinstance(summary, Mapping):
        raise ControllerError(f"{call} returned {shown(summary)}; it must return a dict of "
                              "JSON values")
    try:
        items = _plain(dict(summary))
    except KeyboardInterrupt:
        raise
    except ValueError as exc:
        raise ControllerError(f"{call}: {exc}") from None
    except BaseException as exc:  # noqa: BLE001 - a Mapping of the user's
        raise raised(what, "summary() (reading its items)", exc) from exc
    if len(items) > MAX_SUMMARY_KEYS:
        raise ControllerError(f"{call} returned {len(items)} keys, more than "
                              f"{MAX_SUMMARY_KEYS}")
    reserved = sorted(set(RESERVED_SUMMARY_KEYS) & set(items))
    if reserved:
        raise ControllerError(f"{call} keys {reserved} are reserved (summary.json's "
                              "settings, a sweep table's columns)")
    try:
        return ControllerSummary.model_validate(items).model_dump(exclude_unset=True)
    except ValidationError as exc:
        error = exc.errors()[0]
        key = error["loc"][0] if error["loc"] else None
        if error["type"] == "invalid_key" or not isinstance(key, str):
            raise ControllerError(f"{call} key {shown(key)} is not text of 1 to 200 "
                                  "characters") from None
        value = items.get(key)
        if key == "neurons_final":
            raise ControllerError(f"{call} key 'neurons_final' must be an integer from 0 to "
                                  f"{MAX_NEURONS}, got {shown(value)}") from None
        if len(key) > 200:
            raise ControllerError(f"{call} key {shown(key)} is longer than 200 "
                                  "characters") from None
        raise ControllerError(f"{call} key {key!r}: {shown(value)} is not a JSON value "
                              f"({_JSON_KINDS}; integers within 64 bits, text of at most "
                              f"{MAX_SUMMARY_TEXT} characters)") from None


def read_only_reference(reference: Reference) -> Reference:
    """A copy of ``reference`` whose arrays cannot be written (for a user's controller:
    the run keeps its own)."""
    def frozen(array: np.ndarray) -> np.ndarray:
        out = np.array(array, dtype=float)
        out.flags.writeable = False
        return out

    return dataclasses.replace(reference, **{
        f.name: frozen(getattr(reference, f.name)) for f in dataclasses.fields(reference)
        if isinstance(getattr(reference, f.name), np.ndarray)})


def check_class(cls, what: str) -> None:
    """Refuse ``cls`` unless it is a class with the protocol's methods (``what``
    names it in the message)."""
    if not inspect.isclass(cls):
        raise ConfigError(f"{what} is not a class (got {type(cls).__name__})")
    _refuse_missing(cls, what, [m for m in _METHODS if not callable(getattr(cls, m, None))])


def check_controller(controller, what: str) -> tuple[str, tuple[str, ...]]:
    """Refuse ``controller`` unless it has every member of :class:`ControllerProtocol`,
    a non-empty string ``name`` and a tuple of distinct strings ``extra_columns``;
    the two, as read (once: a property may change them)."""
    _refuse_missing(controller, what, [m for m in MEMBERS if not _has(controller, m)])
    name = plugin_call(what, "name", getattr, controller, "name")
    if not isinstance(name, str) or not name.strip():
        raise ConfigError(f"{what}: name must be a non-empty string, got {shown(name)}")
    columns = plugin_call(what, "extra_columns", getattr, controller, "extra_columns")
    if (not isinstance(columns, tuple) or not all(type(c) is str and c for c in columns)
            or len(set(columns)) != len(columns)):
        raise ConfigError(f"{what}: extra_columns must be a tuple of distinct non-empty "
                          f"strings, got {shown(columns)}")
    return name, columns


def _has(obj, member: str) -> bool:
    """Whether ``obj`` has ``member``, without running a property (``extra`` may
    exist only once the controller has started)."""
    try:
        inspect.getattr_static(obj, member)
    except AttributeError:
        return False
    return True


def _refuse_missing(obj, what: str, missing: list[str]) -> None:
    if missing:
        raise ConfigError(f"{what} is not a controller: it has no {', '.join(missing)} "
                          "(see nfc.control.protocol)")
