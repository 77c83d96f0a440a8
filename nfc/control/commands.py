"""Command profiles: piecewise time functions with exact derivatives.

A profile is a list of knots ``(t_i, v_i)`` with strictly increasing times
(the first time may be > 0) and one interpolation:

* ``step``: piecewise constant, value ``v_i`` on ``[t_i, t_{i+1})``, so the
  value jumps *at* ``t_i``; derivative 0.
* ``linear``: straight segments; the derivative is the slope of the segment
  to the right of ``t`` (at a knot, the slope of the segment that starts there).
* ``smooth``: C1 "smoothstep" on each segment,
  ``v_i + (v_{i+1} - v_i) * (3 s^2 - 2 s^3)`` with
  ``s = (t - t_i) / (t_{i+1} - t_i)``: zero slope at every knot and monotone
  between knots (no overshoot); the derivative is the exact analytic one.

Before the first knot the value is ``v_0`` and from the last knot on it is the
last value; the derivative is 0 there.

Simulations precompute every frame's command with the vectorised
:meth:`CommandProfile.sample`; :meth:`CommandProfile.value` and
:meth:`CommandProfile.derivative` are scalar conveniences built on it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from numbers import Real

import numpy as np

from nfc.errors import ConfigError

INTERPOLATIONS: tuple[str, ...] = ("step", "linear", "smooth")


def _as_finite_floats(numbers: object, what: str) -> tuple[float, ...]:
    items = tuple(numbers)  # type: ignore[call-overload]
    for item in items:
        if isinstance(item, bool) or not isinstance(item, Real) or not math.isfinite(item):
            raise ConfigError(f"command profile {what} must be finite numbers, got {item!r}")
    return tuple(float(item) for item in items)


@dataclass(frozen=True)
class CommandProfile:
    """A command as a function of time; see the module docstring for the semantics.

    ``times_s`` and ``values`` are stored as tuples of floats.  Construction
    raises :class:`ConfigError` for an unknown interpolation, no knots,
    lengths that differ, non-finite numbers or times that do not strictly
    increase.
    """

    interp: str
    times_s: tuple[float, ...]
    values: tuple[float, ...]

    def __post_init__(self) -> None:
        if self.interp not in INTERPOLATIONS:
            raise ConfigError(
                f"unknown command interpolation {self.interp!r} "
                f"(expected one of: {', '.join(INTERPOLATIONS)})"
            )
        times_s = _as_finite_floats(self.times_s, "times")
        values = _as_finite_floats(self.values, "values")
        if not times_s or len(times_s) != len(values):
            raise ConfigError(
                "command profile needs at least one knot and as many values as times, "
                f"got {len(times_s)} times and {len(values)} values"
            )
        for index in range(1, len(times_s)):
            if times_s[index] <= times_s[index - 1]:
                raise ConfigError(
                    "command profile times must be strictly increasing, got "
                    f"{times_s[index]:g} s after {times_s[index - 1]:g} s (knot {index + 1})"
                )
        # normalised copies: frozen dataclasses can only be set this way
        object.__setattr__(self, "times_s", times_s)
        object.__setattr__(self, "values", values)

    @classmethod
    def constant(cls, value: float) -> CommandProfile:
        """The profile that is ``value`` at all times."""
        return cls("step", (0.0,), (value,))

    def sample(self, times_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Values and time derivatives (per second) at ``times_s``, of the same shape."""
        time_s = np.asarray(times_s, dtype=float)
        knots_s = np.asarray(self.times_s)
        knot_values = np.asarray(self.values)
        if self.interp == "step" or len(knots_s) == 1:
            return _sample_step(knots_s, knot_values, time_s)
        if self.interp == "linear":
            return _sample_linear(knots_s, knot_values, time_s)
        return _sample_smooth(knots_s, knot_values, time_s)

    def value(self, t_s: float) -> float:
        """Value at time ``t_s``."""
        return float(self.sample(np.asarray(t_s, dtype=float))[0])

    def derivative(self, t_s: float) -> float:
        """Time derivative (per second) at time ``t_s``."""
        return float(self.sample(np.asarray(t_s, dtype=float))[1])


def _sample_step(
    knots_s: np.ndarray, knot_values: np.ndarray, time_s: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    # side="right": a time equal to t_i already belongs to knot i (jump AT t_i)
    index = np.maximum(np.searchsorted(knots_s, time_s, side="right") - 1, 0)
    return knot_values[index], np.zeros_like(time_s)


def _segments(
    knots_s: np.ndarray, time_s: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per time: its segment index, the segment duration and the clamped position s in [0, 1].

    Times before the first knot map to s = 0 of the first segment and times
    from the last knot on to s = 1 of the last one, which yields the constant
    extrapolation.
    """
    index = np.clip(np.searchsorted(knots_s, time_s, side="right") - 1, 0, len(knots_s) - 2)
    start_s = knots_s[index]
    span_s = knots_s[index + 1] - start_s
    fraction = np.clip((time_s - start_s) / span_s, 0.0, 1.0)
    return index, span_s, fraction


def _sample_linear(
    knots_s: np.ndarray, knot_values: np.ndarray, time_s: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    index, span_s, fraction = _segments(knots_s, time_s)
    rise = knot_values[index + 1] - knot_values[index]
    inside = (time_s >= knots_s[0]) & (time_s < knots_s[-1])
    return knot_values[index] + rise * fraction, np.where(inside, rise / span_s, 0.0)


def _sample_smooth(
    knots_s: np.ndarray, knot_values: np.ndarray, time_s: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    index, span_s, fraction = _segments(knots_s, time_s)
    rise = knot_values[index + 1] - knot_values[index]
    shape = fraction * fraction * (3.0 - 2.0 * fraction)
    # d/dt of 3s^2 - 2s^3 is 6 s (1 - s) / span; it vanishes where s is clamped
    slope_per_s = 6.0 * fraction * (1.0 - fraction) / span_s
    return knot_values[index] + rise * shape, rise * slope_per_s


#: The tracked command channels: name -> (measured column, commanded column,
#: unit suffix of their error) -- alpha and beta [deg], mu_dot [deg/s].
CHANNELS = {"alpha": ("alpha_deg", "alpha_cmd_deg", "deg"),
            "beta": ("beta_deg", "beta_cmd_deg", "deg"),
            "mu_dot": ("mu_dot_dps", "mu_dot_cmd_dps", "dps")}
