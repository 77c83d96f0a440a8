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
   optional (0 without it), any other key must not be one of the run's metrics.
6. ``name`` -- a short name, the ``controller`` of ``summary.json``.

:func:`check_controller` checks an object's members once, before it flies.
Importing this module imports neither JSBSim nor numba.
"""
from __future__ import annotations

import inspect
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from ..errors import ConfigError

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


def check_class(cls, what: str) -> None:
    """Refuse ``cls`` unless it is a class with the protocol's methods (``what``
    names it in the message)."""
    if not inspect.isclass(cls):
        raise ConfigError(f"{what} is not a class (got {type(cls).__name__})")
    _refuse_missing(cls, what, [m for m in _METHODS if not callable(getattr(cls, m, None))])


def check_controller(controller, what: str) -> None:
    """Refuse ``controller`` unless it has every member of :class:`ControllerProtocol`,
    a non-empty string ``name`` and a tuple of distinct strings ``extra_columns``."""
    _refuse_missing(controller, what, [m for m in MEMBERS if not _has(controller, m)])
    name = controller.name
    if not isinstance(name, str) or not name.strip():
        raise ConfigError(f"{what}: name must be a non-empty string, got {name!r}")
    columns = controller.extra_columns
    if (not isinstance(columns, tuple) or not all(isinstance(c, str) and c for c in columns)
            or len(set(columns)) != len(columns)):
        raise ConfigError(f"{what}: extra_columns must be a tuple of distinct non-empty "
                          f"strings, got {columns!r}")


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
