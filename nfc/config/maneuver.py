"""Parametric maneuvers: a stability-axis roll or a doublet from a handful of numbers.

A scenario may give ``maneuver:`` instead of ``commands:``, ``throttle:`` and
``duration_s:``; :func:`expand` writes those three from it, so everything
downstream (the runner, sweeps, metrics) sees an ordinary scenario, and a
sweep can vary ``maneuver.<field>`` like any other number.

The roll (the paper's maneuver, section 3.4, generalised)::

    maneuver:
      type: stability_axis_roll
      alpha_deg: 30        # alpha held through the roll [deg]
      mu_dot_dps: 30       # roll rate about the velocity vector [deg/s]
      roll_deg: 180        # roll angle about the velocity vector [deg]
      shape: smooth        # smooth (C1 cubic ramps) or sharp (linear ramps)
      throttle: full       # full (to 1 in the first second) or trim (held)
      direction: right     # right (mu_dot > 0) or left (the same roll mirrored)

Timeline: alpha from trim to ``alpha_deg`` over ``pull_s`` (from t = 0);
the roll starts ``hold_s`` later: mu_dot ramps to ``mu_dot_dps`` over
``ramp_s``, holds, and ramps back to 0 over ``ramp_s``, the hold chosen so
that the roll angle, the integral of the commanded mu_dot, is exactly
``roll_deg`` (each ramp contributes half its duration at full rate, for both
shapes); alpha is held ``hold_s`` past the roll and returns to trim over
``recover_s``; the run ends ``settle_s`` after that.  beta is commanded 0.

The doublet (:class:`Doublet`, the closed-loop counterpart of the open-loop
``doublet.yaml``: a fast alpha reversal, then a roll-rate reversal)::

    maneuver:
      type: doublet
      alpha_high_deg: 6    # first level of the alpha doublet [deg]
      alpha_low_deg: 0     # second level [deg]
      mu_dot_dps: 15       # roll-rate doublet: +mu_dot_dps, then -mu_dot_dps [deg/s]
      ramp_s: 0.5          # each change of level [s]
      hold_s: 1.0          # each level held [s]
      shape: smooth
      throttle: trim

Timeline: at ``start_s`` alpha ramps from trim to ``alpha_high_deg``, holds,
ramps to ``alpha_low_deg``, holds and ramps back to trim; ``gap_s`` later
mu_dot ramps to ``+mu_dot_dps``, holds, reverses to ``-mu_dot_dps`` over one
ramp, holds and ramps to 0 (the commanded bank angle returns to 0); the run
ends ``settle_s`` after that.  Every ramp takes ``ramp_s`` and every hold
``hold_s``.  The defaults are ``pid_doublet.yaml``'s commands.
"""
from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from ..io.schema import Model, invalid, number

Positive = number(gt=0, le=600)
NonNegative = number(ge=0, le=600)
#: Interpolation of each shape (:mod:`nfc.control.commands`).
SHAPES = {"smooth": "smooth", "sharp": "linear"}


class StabilityAxisRoll(Model):
    """The parameters of the module docstring; times [s], angles [deg], rates [deg/s]."""

    type: Literal["stability_axis_roll"] = "stability_axis_roll"
    alpha_deg: number(ge=-20, le=60) = 30.0
    mu_dot_dps: number(gt=0, le=360) = 30.0
    roll_deg: number(gt=0, le=3600) = 180.0
    shape: Literal["smooth", "sharp"] = "smooth"
    throttle: Literal["full", "trim"] = "full"
    direction: Literal["right", "left"] = "right"
    pull_s: Positive = 3.0
    hold_s: NonNegative = 2.0
    ramp_s: Positive = 1.0
    recover_s: Positive = 4.0
    settle_s: Positive = 7.0

    @model_validator(mode="after")
    def _roll_fits_its_ramps(self) -> StabilityAxisRoll:
        if self.roll_deg <= self.mu_dot_dps * self.ramp_s:
            raise invalid(f"must exceed mu_dot_dps x ramp_s = "
                          f"{self.mu_dot_dps * self.ramp_s:g} deg, the roll of the two ramps "
                          f"alone, got {self.roll_deg:g}: lower ramp_s or mu_dot_dps",
                          "roll_deg")
        return self

    @property
    def roll_hold_s(self) -> float:
        """Time at full roll rate: roll_deg / mu_dot_dps minus one ramp [s]."""
        return self.roll_deg / self.mu_dot_dps - self.ramp_s

    def times_s(self) -> dict[str, float]:
        """The events of the timeline [s]."""
        roll_start = self.pull_s + self.hold_s
        roll_end = roll_start + 2 * self.ramp_s + self.roll_hold_s
        recover = roll_end + self.hold_s
        return {"roll_start": roll_start, "roll_end": roll_end, "recover": recover,
                "end": recover + self.recover_s + self.settle_s}

    def expand(self) -> dict:
        """``commands``, ``throttle`` and ``duration_s`` in the scenario file's format."""
        t = self.times_s()
        interp = SHAPES[self.shape]
        r0, r1 = t["roll_start"], t["roll_end"]
        rate = self.mu_dot_dps if self.direction == "right" else -self.mu_dot_dps
        commands = {
            "alpha_deg": {"interp": interp, "points": [
                [0.0, "trim"], [self.pull_s, self.alpha_deg], [t["recover"], self.alpha_deg],
                [t["recover"] + self.recover_s, "trim"]]},
            "beta_deg": 0.0,
            "mu_dot_dps": {"interp": interp, "points": [
                [0.0, 0.0], [r0, 0.0], [r0 + self.ramp_s, rate], [r1 - self.ramp_s, rate],
                [r1, 0.0]]},
        }
        return {"commands": commands, "throttle": _throttle(self.throttle),
                "duration_s": t["end"]}


def _throttle(setting: str) -> dict | str:
    """The throttle profile of ``full`` (to 1 in the first second) or ``trim`` (held)."""
    return ({"interp": "linear", "points": [[0.0, "trim"], [1.0, 1.0]]}
            if setting == "full" else "trim")


class Doublet(Model):
    """The doublet of the module docstring; times [s], angles [deg], rates [deg/s]."""

    type: Literal["doublet"] = "doublet"
    alpha_high_deg: number(ge=-20, le=60) = 6.0
    alpha_low_deg: number(ge=-20, le=60) = 0.0
    mu_dot_dps: number(ge=0, le=360) = 15.0
    shape: Literal["smooth", "sharp"] = "smooth"
    throttle: Literal["full", "trim"] = "trim"
    start_s: NonNegative = 1.0
    ramp_s: Positive = 0.5
    hold_s: NonNegative = 1.0
    gap_s: NonNegative = 1.0
    settle_s: Positive = 3.0

    def times_s(self) -> dict[str, float]:
        """The events of the timeline [s]: each doublet's start and end, the run's end."""
        length = 3 * self.ramp_s + 2 * self.hold_s
        alpha_end = self.start_s + length
        roll_start = alpha_end + self.gap_s
        roll_end = roll_start + length
        return {"alpha_start": self.start_s, "alpha_end": alpha_end,
                "roll_start": roll_start, "roll_end": roll_end,
                "end": roll_end + self.settle_s}

    def expand(self) -> dict:
        """``commands``, ``throttle`` and ``duration_s`` in the scenario file's format."""
        t = self.times_s()
        ramp, hold = self.ramp_s, self.hold_s
        a0 = self.start_s
        alpha = [[0.0, "trim"], [a0, "trim"], [a0 + ramp, self.alpha_high_deg],
                 [a0 + ramp + hold, self.alpha_high_deg],
                 [a0 + 2 * ramp + hold, self.alpha_low_deg],
                 [a0 + 2 * ramp + 2 * hold, self.alpha_low_deg], [t["alpha_end"], "trim"]]
        r0, rate = t["roll_start"], self.mu_dot_dps
        mu_dot = [[0.0, 0.0], [r0, 0.0], [r0 + ramp, rate], [r0 + ramp + hold, rate],
                  [r0 + 2 * ramp + hold, -rate], [r0 + 2 * ramp + 2 * hold, -rate],
                  [t["roll_end"], 0.0]]
        interp = SHAPES[self.shape]
        commands = {"alpha_deg": {"interp": interp, "points": _distinct(alpha)},
                    "beta_deg": 0.0,
                    "mu_dot_dps": {"interp": interp, "points": _distinct(mu_dot)}}
        return {"commands": commands, "throttle": _throttle(self.throttle),
                "duration_s": t["end"]}


def _distinct(points: list[list]) -> list[list]:
    """``points`` without a knot at the time of the one before it (a zero hold or a
    start at 0), which a command profile refuses: its times must increase."""
    out = [points[0]]
    for point in points[1:]:
        if point[0] > out[-1][0]:
            out.append(point)
        else:
            out[-1] = point
    return out


#: A maneuver of either type, told apart by ``type`` (a scenario file may leave out
#: ``type: stability_axis_roll``: the scenario reader writes it in).
Maneuver = Annotated[StabilityAxisRoll | Doublet, Field(discriminator="type")]
#: The type a maneuver mapping without ``type`` has.
DEFAULT_TYPE = "stability_axis_roll"
#: The fields each maneuver type takes (``type`` aside), for sweeps' ``maneuver.<field>``.
FIELDS = {cls.model_fields["type"].default: [n for n in cls.model_fields if n != "type"]
          for cls in (StabilityAxisRoll, Doublet)}

#: Scenario keys a maneuver writes (a scenario with ``maneuver:`` may not give them).
EXPANDED_KEYS = ("commands", "throttle", "duration_s")
