"""Metrics of a run: the keys of every ``summary.json``.

=============================== ================================================
key                             meaning
=============================== ================================================
scenario, aircraft              names
controller                      none, p, rbf, grbf (``_linear``: on the linear model)
complete                        false if the run stopped early (``stop_reason`` says why)
diverged                        true if it stopped early (left the data's range or a
                                state became non-finite)
alpha_rms_err_deg               RMS of alpha - alpha_cmd over the run [deg]
alpha_max_err_deg               max |alpha - alpha_cmd| [deg]
mu_dot_rms_err_dps              RMS of mu_dot - mu_dot_cmd [deg/s]
mu_dot_max_err_dps              max |mu_dot - mu_dot_cmd| [deg/s]
beta_rms_err_deg                RMS of beta - beta_cmd [deg]
beta_max_abs_deg                max |beta| [deg]
neurons_final                   hidden units at the end (left out without a network:
                                open loop, p, p_inner, p_sched; issue 34)
roll_deg, roll_cmd_deg, ...     maneuver completion: the roll about the velocity
                                vector reached and commanded, the largest lag,
                                the share reached, whether the roll was flown,
                                the heading and flight-path changes
                                (:mod:`nfc.campaign.completion`)
*Surface positions* (s: elevator, aileron, rudder; the ``<s>_deg`` columns)
<s>_max_abs_deg                 max |deflection| of surface s [deg]
<s>_position_limit_frac         fraction of frames with s at a position limit
<s>_rate_limit_frac             fraction of frames with s moving at its rate limit
<s>_limit_frac                  fraction of frames at a position or a rate limit
*Surface commands* (what the controller asked for, before the actuator)
<s>_cmd_max_abs_deg             max |command| of surface s [deg]
<s>_cmd_position_limit_frac     fraction of frames with the command *beyond* a
                                position limit (further than the surface can go)
<s>_cmd_rate_limit_frac         fraction of frames with the command moving faster
                                than the rate limit (backward difference / dt)
<s>_cmd_limit_frac              fraction of frames beyond a position or a rate limit
*Settling and limit cycles* (closed loop; :data:`SETTLE_TIME_S` etc. below)
commands_quiet_from_s           time of the last change of any tracked command
                                (alpha, beta, mu_dot) [s]; 0 if they never change
settling_basis                  ``last_command_change`` or ``final_window``: what
                                ``settled`` was judged on (below)
final_window_start_s            start of the final window (the last
                                :data:`FINAL_WINDOW_S` of the run) [s]
alpha_settle_time_s, ...        per channel (alpha, beta, mu_dot): time from the
                                last command change until the error stays below
                                its threshold to the end [s]; null if it never
                                does, or under ``final_window``
alpha_final_err_max_deg,        per channel: max |error| over the final window
beta_final_err_max_deg,         [deg, deg, deg/s]
mu_dot_final_err_max_dps
alpha_final_err_swings, ...     per channel: swings of the error in the final
                                window (:func:`count_swings`) of at least twice
                                its threshold
<s>_final_cmd_ptp_deg           peak-to-peak of the command of s over the final
                                window, its finite values [deg]
<s>_final_cmd_swings            swings of the command of s in the final window of
                                at least :data:`SURFACE_SWING_FRACTION` of its
                                travel
settled                         every error settled (below)
unstable                        the run oscillates or ends on a stop (below)
unstable_reason                 why ``unstable`` is true, one line; null if false
sim_time_s                      simulated time [s]
frames                          rows of the time series
substeps                        JSBSim integration steps per frame of the run
                                (scenario ``substeps:``, else the profile's, or
                                ``--substeps``); null on the linear plant
wall_time_s                     wall-clock time of the run [s]
*(controller keys)*             what the controller's ``summary()`` adds besides
                                ``neurons_final`` (:mod:`nfc.control.protocol`;
                                the built-in controllers: ``design_vt_mps``, the
                                speed K_p was designed at [m/s], and with
                                ``inner.roll_rate_limit_dps`` set
                                ``roll_rate_limited_frac``, the fraction of frames
                                whose roll-rate command the limit cut, and with
                                ``inner.alpha_rate_limit_dps`` set
                                ``alpha_rate_limited_frac``, likewise for alpha)
=============================== ================================================

Tracking metrics are ``null`` for a run without commands.

**Commands versus positions.**  A surface's actuator (first-order lag, rate
limit, clip at the stops) sits between the command and the position: a
rudder commanded to 32.5 deg sits at 29.998 deg, so the position keys can
report no saturation while the controller asks for more than the aircraft
has.  The command keys see that.  A command *at* a stop is not beyond it
(within ``1e-6``: ``_LIMIT_TOL``); its rate is the backward difference over one
frame (none in the first frame).  Under a controller the commands are the
``<s>_cmd_deg`` columns; open loop they are trim plus the scenario's offsets,
which :func:`~nfc.campaign.runner.run_scenario` keeps in ``result.info["surface_cmd_deg"]``
(the time series has the positions only), as it keeps what a controller without
those columns returned (a user's controller); a result with neither has these
keys ``null``.

**Settling.**  A flight-test engineer steps a command and watches whether the
aircraft settles.  Here the reference is the last change of any tracked
command (tolerance :data:`COMMAND_CHANGE_TOL` per frame).  If at least
:data:`SETTLE_TIME_S` + :data:`FINAL_WINDOW_S` of the run follow it
(``settling_basis`` ``last_command_change``), each error must fall below its
threshold (:data:`ERROR_THRESHOLDS`: 1 deg on alpha and beta -- the paper's
bound on beta -- and 3 deg/s on mu_dot, 10 % of its 30 deg/s roll) within
``SETTLE_TIME_S`` = 3 s and stay below it to the end: three time constants of
the slowest closed-loop eigenvalue of the design (real part -1.05 /s, in
``nfc reproduce``'s design.json), i.e. a linear error down to 5 %.  If the commands never
go quiet, or too late for that (the paper's roll returns alpha to trim 2 s
before its end), ``settling_basis`` is ``final_window`` and each error must
stay below its threshold throughout the final window.  ``settled`` is true if
every channel passes.  Not settling alone is no instability: a proportional
controller holds a steady offset.

**Instability.**  ``unstable`` is true if, in the final window,

* a surface command makes :data:`MIN_SWINGS` (4, two full cycles) or more
  swings of at least :data:`SURFACE_SWING_FRACTION` (10 %) of the surface's
  travel (aileron of +-20 deg: 4 deg), or an error makes 4 or more swings of at
  least twice its threshold (an oscillation of +-threshold): a limit cycle,
  on the stops or not.  A swing is a move between alternating extremes
  (:func:`count_swings`), so noise smaller than the amplitude and one
  overshoot of a damped response do not count; or
* a surface command is at or beyond a stop in the last frame; or
* a tracked error reaches :data:`DEPARTURE_FACTOR` (5) times its threshold in
  the final window (5 deg on alpha or beta, 15 deg/s on mu_dot): the aircraft
  departed from the command -- a deep stall at full nose-down elevator, say --
  and has not come back.  An offset or a slow settle is far smaller: over the
  envelope suite P's final-window errors stay below twice the thresholds.

Calibration: over the shipped maneuvers and the three shipped sweeps (about 150
closed-loop runs) every run that settles or tracks makes at most 3 such swings
in its final window (3: the 10 s ``tests/data/maneuvers/short_roll.yaml``, whose
final window still holds the roll arrest and the return of alpha); every limit
cycle found (the GRBFN after a roll at low speed or with 30-40 % surface
effectiveness) makes 5 to 15 on each surface, at about 1 Hz.  A 4 s window
with 4 swings sees oscillations faster than about 0.5 Hz; slower ones (or a
monotonic drift) show only as ``settled`` false.  Commands that oscillate on
purpose (doublets to the end) would be flagged too.  In turbulence the
surface commands chatter frame to frame (rate-limited positions show it as
well): such runs are flagged.
``unstable`` is judged on the frames flown, independently of ``diverged``
(which says that the run stopped early).  Open loop (no controller: nothing
tracks the commands; ``result.info["closed_loop"]`` false) every settling key,
``settled`` and ``unstable`` are ``null``.

The checks are small pure functions on arrays (:func:`command_saturation`,
:func:`last_change_index`, :func:`settle_time`, :func:`count_swings`,
:func:`settling_and_stability`); :func:`summarize` calls them.
"""
from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from . import completion
from ..control.commands import CHANNELS
from ..errors import ConfigError
from ..plant.profile import SURFACE_NAMES as SURFACES

#: Settling thresholds on |measured - commanded| [deg, deg, deg/s].
ERROR_THRESHOLDS = {"alpha": 1.0, "beta": 1.0, "mu_dot": 3.0}
#: Time an error may take to settle after the last command change [s].
SETTLE_TIME_S = 3.0
#: The final window, over which oscillations (and, without a quiet command, the
#: errors) are judged [s].
FINAL_WINDOW_S = 4.0
#: A tracked command "changes" between frames by more than this [deg, deg/s].
COMMAND_CHANGE_TOL = 1e-6
#: Swings in the final window that make an oscillation (two full cycles).
MIN_SWINGS = 4
#: A surface command's swing counts from this fraction of the surface's travel.
SURFACE_SWING_FRACTION = 0.1
#: An error's swing counts from this multiple of its threshold.
ERROR_SWING_FACTOR = 2.0
#: An error of this multiple of its threshold in the final window is a departure.
DEPARTURE_FACTOR = 5.0
_UNITS = {"deg": "deg", "dps": "deg/s"}  # unit suffix -> unit text
# A surface is "at" a limit within these tolerances (JSBSim clips exactly);
# a command is "beyond" one by more than them.
_POSITION_TOL_DEG = 1e-6
_RATE_TOL = 1e-6
_LIMIT_TOL = 1e-6


def _err(result, measured: str, commanded: str):
    if commanded not in result.columns:
        return None, None
    e = result.column(measured) - result.column(commanded)
    return float(np.sqrt(np.mean(e**2))), float(np.max(np.abs(e)))


def surface_limits(values: np.ndarray, dt_s: float, limits_deg, rate_limit_dps) -> dict:
    """Max |deflection| and the fractions of frames at position and rate limits."""
    lo, hi = limits_deg
    at_pos = (values <= lo + _POSITION_TOL_DEG) | (values >= hi - _POSITION_TOL_DEG)
    at_rate = np.zeros(len(values), dtype=bool)
    if rate_limit_dps and len(values) > 1:
        rate = np.abs(np.diff(values)) / dt_s
        at_rate[1:] = rate >= rate_limit_dps * (1 - _RATE_TOL)
    n = max(len(values), 1)
    return {"max_abs_deg": float(np.max(np.abs(values))) if len(values) else 0.0,
            "position_limit_frac": float(np.sum(at_pos) / n),
            "rate_limit_frac": float(np.sum(at_rate) / n),
            "limit_frac": float(np.sum(at_pos | at_rate) / n)}


def command_saturation(command_deg: np.ndarray, dt_s: float, limits_deg,
                       rate_limit_dps) -> dict:
    """Max |command| and the fractions of frames with the command beyond a position
    limit, moving faster than the rate limit (backward difference / ``dt_s``; the
    first frame has no rate), or either.  ``rate_limit_dps`` None: no rate limit."""
    c = np.asarray(command_deg, float)
    lo, hi = limits_deg
    beyond_pos = (c < lo - _LIMIT_TOL) | (c > hi + _LIMIT_TOL)
    beyond_rate = np.zeros(len(c), dtype=bool)
    if rate_limit_dps and len(c) > 1:
        beyond_rate[1:] = np.abs(np.diff(c)) / dt_s > rate_limit_dps * (1 + _RATE_TOL)
    n = max(len(c), 1)
    return {"max_abs_deg": float(np.max(np.abs(c))) if len(c) else 0.0,
            "position_limit_frac": float(np.sum(beyond_pos) / n),
            "rate_limit_frac": float(np.sum(beyond_rate) / n),
            "limit_frac": float(np.sum(beyond_pos | beyond_rate) / n)}


def last_change_index(commands: np.ndarray, tol: float = COMMAND_CHANGE_TOL) -> int:
    """The frame at which the commands (n,) or (n, k) last change: the first frame
    of their final values (0 if they never change by more than ``tol``)."""
    c = np.asarray(commands, float).reshape(len(commands), -1)
    changed = np.flatnonzero(np.any(np.abs(np.diff(c, axis=0)) > tol, axis=1))
    return int(changed[-1] + 1) if len(changed) else 0


def settle_time(time_s: np.ndarray, error: np.ndarray, threshold: float,
                from_s: float) -> float | None:
    """Time after ``from_s`` at which |error| falls below ``threshold`` (strictly)
    and stays below it to the end; 0 if it is below throughout, None if it is
    not below at the end."""
    t, e = np.asarray(time_s, float), np.abs(np.asarray(error, float))
    start = int(np.searchsorted(t, from_s - 1e-9))
    outside = np.flatnonzero(~(e[start:] < threshold))  # NaN counts as outside
    if not len(outside):
        return 0.0
    k = start + outside[-1] + 1
    return float(t[k] - from_s) if k < len(t) else None


def count_swings(values: np.ndarray, amplitude: float) -> int:
    """Swings of ``values``: monotone moves of at least ``amplitude`` between
    alternating extremes.  A turning point is confirmed once the signal has come
    back from it by ``amplitude``, so ripple smaller than that does not count; a
    last move of at least ``amplitude`` counts though it has not turned.  A ramp
    or a step is one swing, a square wave with edges of at least ``amplitude``
    one per edge, a sinusoid of peak-to-peak >= ``amplitude`` two per cycle.
    Non-finite values are skipped; ``amplitude`` must be > 0 and finite, else 0."""
    if not (amplitude > 0 and math.isfinite(amplitude)):
        return 0
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    if len(v) == 0:
        return 0
    done, direction = 0, 0
    low = high = extreme = float(v[0])
    for x in v[1:].tolist():
        if direction == 0:  # no move of `amplitude` yet: which way is the first?
            low, high = min(low, x), max(high, x)
            if x - low >= amplitude:
                direction, extreme = 1, x
            elif high - x >= amplitude:
                direction, extreme = -1, x
        elif direction > 0:
            if x > extreme:
                extreme = x
            elif extreme - x >= amplitude:
                done, direction, extreme = done + 1, -1, x
        else:
            if x < extreme:
                extreme = x
            elif x - extreme >= amplitude:
                done, direction, extreme = done + 1, 1, x
    return done + (direction != 0)


def _on_stop(value: float, limits_deg) -> bool:
    lo, hi = limits_deg
    return bool(value <= lo + _LIMIT_TOL or value >= hi - _LIMIT_TOL)


def settling_and_stability(time_s: np.ndarray, errors: Mapping[str, np.ndarray],
                           commands: np.ndarray | None,
                           surface_commands: Mapping[str, np.ndarray],
                           limits_deg: Mapping[str, tuple[float, float]]) -> dict:
    """The settling and limit-cycle keys (module docstring) of one closed-loop run.

    ``errors`` maps channel (alpha, beta, mu_dot) to measured - commanded per
    frame; ``commands`` (n, k) the tracked commands (None: constant);
    ``surface_commands`` maps surface to its command [deg]; ``limits_deg`` maps
    surface to (lo, hi) (a surface without one is not judged on stops or swings).
    """
    t = np.asarray(time_s, float)
    end = float(t[-1])
    quiet = last_change_index(commands) if commands is not None and len(commands) else 0
    quiet_s = float(t[quiet])
    by_change = end - quiet_s >= SETTLE_TIME_S + FINAL_WINDOW_S - 1e-9
    window = t >= end - FINAL_WINDOW_S - 1e-9
    out = {"commands_quiet_from_s": quiet_s,
           "settling_basis": "last_command_change" if by_change else "final_window",
           "final_window_start_s": float(t[window][0])}
    reasons, settled = [], True
    for name, e in errors.items():
        unit = CHANNELS[name][2]
        threshold = ERROR_THRESHOLDS[name]
        e = np.asarray(e, float)
        final = np.abs(e[window])
        if by_change:
            ts = settle_time(t, e, threshold, quiet_s)
            ok = ts is not None and ts <= SETTLE_TIME_S
        else:
            ts = None
            ok = bool(np.all(final < threshold))
        swings = count_swings(e[window], ERROR_SWING_FACTOR * threshold)
        settled &= ok
        out[f"{name}_settle_time_s"] = ts
        out[f"{name}_final_err_max_{unit}"] = float(np.max(final))
        out[f"{name}_final_err_swings"] = swings
        if swings >= MIN_SWINGS:
            reasons.append(f"{name} error oscillates ({swings} swings of at least "
                           f"{ERROR_SWING_FACTOR * threshold:g} {_UNITS[unit]} in the final "
                           f"{FINAL_WINDOW_S:g} s)")
        if not np.max(final) < DEPARTURE_FACTOR * threshold:  # NaN: departed too
            reasons.append(f"{name} error reaches {np.max(final):.1f} {_UNITS[unit]} in the "
                           f"final {FINAL_WINDOW_S:g} s, beyond "
                           f"{DEPARTURE_FACTOR * threshold:g} {_UNITS[unit]}: departed from "
                           "the command")
    for s, c in surface_commands.items():
        c = np.asarray(c, float)
        lim = limits_deg.get(s)
        travel = (lim[1] - lim[0]) if lim else math.inf
        amplitude = SURFACE_SWING_FRACTION * travel
        swings = count_swings(c[window], amplitude) if math.isfinite(travel) else 0
        ptp = _finite_ptp(c[window])
        out[f"{s}_final_cmd_ptp_deg"] = ptp
        out[f"{s}_final_cmd_swings"] = swings
        if swings >= MIN_SWINGS:
            reasons.append(f"{s} command oscillates ({swings} swings of at least "
                           f"{amplitude:g} deg, peak-to-peak {ptp:.1f} deg, "
                           f"in the final {FINAL_WINDOW_S:g} s)")
        if lim and math.isfinite(travel) and _on_stop(c[-1], lim):
            reasons.append(f"{s} command at {c[-1]:.1f} deg in the last frame, on or beyond "
                           f"a stop (travel [{lim[0]:g}, {lim[1]:g}] deg)")
    out["settled"] = bool(settled)
    out["unstable"] = bool(reasons)
    out["unstable_reason"] = "; ".join(reasons) if reasons else None
    return out


def _finite_ptp(values: np.ndarray) -> float:
    """Peak-to-peak of the finite values (0 if none), as :func:`count_swings` skips the
    others: a run stopped early has no command in its last frame."""
    finite = values[np.isfinite(values)]
    return float(np.ptp(finite)) if len(finite) else 0.0


def settling_keys() -> tuple[str, ...]:
    """The keys of :func:`settling_and_stability`, in order (null open loop)."""
    keys = ["commands_quiet_from_s", "settling_basis", "final_window_start_s"]
    for name, (_, _, unit) in CHANNELS.items():
        keys += [f"{name}_settle_time_s", f"{name}_final_err_max_{unit}",
                 f"{name}_final_err_swings"]
    keys += [f"{s}_final_cmd_{m}" for s in SURFACES for m in ("ptp_deg", "swings")]
    return tuple(keys) + ("settled", "unstable", "unstable_reason")


def _surface_commands(result) -> dict[str, np.ndarray] | None:
    """Each surface's command per frame: the controller's columns, or open loop
    what the runner kept in ``info``; None if the result has neither."""
    if all(f"{s}_cmd_deg" in result.columns for s in SURFACES):
        return {s: result.column(f"{s}_cmd_deg") for s in SURFACES}
    kept = result.info.get("surface_cmd_deg")
    if kept and all(s in kept for s in SURFACES):
        n = len(result.data)
        return {s: np.asarray(kept[s], float)[:n] for s in SURFACES}
    return None


def summarize(result, limits: dict | None = None) -> dict:
    """The summary of ``result`` (a :class:`~nfc.campaign.runner.RunResult`).

    ``limits`` maps surface name to ``(limits_deg, rate_limit_dps)``; by default
    the result's own.
    """
    limits = limits or result.info.get("limits", {})
    t = result.column("time_s")
    a_rms, a_max = _err(result, "alpha_deg", "alpha_cmd_deg")
    m_rms, m_max = _err(result, "mu_dot_dps", "mu_dot_cmd_dps")
    b_rms, _ = _err(result, "beta_deg", "beta_cmd_deg")
    beta = result.column("beta_deg")
    out = {
        "scenario": result.scenario, "aircraft": result.aircraft, "controller": result.controller,
        "complete": result.complete, "stop_reason": result.stop_reason,
        "diverged": not result.complete,
        "alpha_rms_err_deg": a_rms, "alpha_max_err_deg": a_max,
        "mu_dot_rms_err_dps": m_rms, "mu_dot_max_err_dps": m_max,
        "beta_rms_err_deg": b_rms, "beta_max_abs_deg": float(np.max(np.abs(beta))),
    }
    if result.info.get("neurons_final") is not None:
        out["neurons_final"] = int(result.info["neurons_final"])
    dt = float(t[1] - t[0]) if len(t) > 1 else 0.0
    no_limit = ((-math.inf, math.inf), None)
    for s in SURFACES:
        lim, rate = limits.get(s, no_limit)
        for key, value in surface_limits(result.column(f"{s}_deg"), dt, lim, rate).items():
            out[f"{s}_{key}"] = value
    commands = _surface_commands(result)
    for s in SURFACES:
        lim, rate = limits.get(s, no_limit)
        sat = command_saturation(commands[s], dt, lim, rate) if commands else {}
        for key in ("max_abs_deg", "position_limit_frac", "rate_limit_frac", "limit_frac"):
            out[f"{s}_cmd_{key}"] = sat.get(key)
    closed_loop = result.info.get("closed_loop", False)
    if closed_loop and commands and all(CHANNELS[c][1] in result.columns for c in CHANNELS):
        errors = {name: result.column(m) - result.column(c) for name, (m, c, _) in CHANNELS.items()}
        tracked = np.column_stack([result.column(c) for _, c, _ in CHANNELS.values()])
        out.update(settling_and_stability(
            t, errors, tracked, commands, {s: limits.get(s, no_limit)[0] for s in SURFACES}))
    else:
        out.update(dict.fromkeys(settling_keys()))
    out.update(_completion(result, t))
    out.update({"sim_time_s": float(t[-1]), "frames": int(len(t)),
                "substeps": result.info.get("substeps"),
                "wall_time_s": float(result.wall_time_s)})
    out.update(_controller_keys(result, out))
    return out


_LIMIT_KEYS = ("max_abs_deg", "position_limit_frac", "rate_limit_frac", "limit_frac")
#: Metrics whose values are text, flags and counts (or null); every other is a number.
TEXT_METRICS = ("scenario", "aircraft", "controller", "stop_reason", "settling_basis",
                "unstable_reason")
FLAG_METRICS = ("complete", "diverged", "settled", "unstable", "roll_flown")
COUNT_METRICS = ("neurons_final", "frames", "substeps")


def metric_keys() -> tuple[str, ...]:
    """Every key :func:`summarize` writes besides the controller's, in order."""
    return (("scenario", "aircraft", "controller", "complete", "stop_reason", "diverged",
             "alpha_rms_err_deg", "alpha_max_err_deg", "mu_dot_rms_err_dps",
             "mu_dot_max_err_dps", "beta_rms_err_deg", "beta_max_abs_deg", "neurons_final")
            + tuple(f"{s}_{k}" for s in SURFACES for k in _LIMIT_KEYS)
            + tuple(f"{s}_cmd_{k}" for s in SURFACES for k in _LIMIT_KEYS)
            + settling_keys() + completion.KEYS
            + ("sim_time_s", "frames", "substeps", "wall_time_s"))


def metric_kind(key: str) -> str:
    """What the metric ``key`` holds besides null: ``text``, ``flag``, ``count`` (an
    integer) or ``number``."""
    if key in TEXT_METRICS:
        return "text"
    if key in FLAG_METRICS:
        return "flag"
    if key in COUNT_METRICS or key.endswith("_swings"):
        return "count"
    return "number"


def _completion(result, t: np.ndarray) -> dict:
    """The maneuver-completion keys of :mod:`nfc.campaign.completion` (the roll keys
    null without a mu_dot command, the path keys without the Euler angles)."""
    out = dict.fromkeys(completion.KEYS)
    if "mu_dot_cmd_dps" in result.columns:
        out.update(completion.roll_completion(t, result.column("mu_dot_dps"),
                                              result.column("mu_dot_cmd_dps")))
    angles = ("alpha_deg", "beta_deg", "phi_deg", "theta_deg", "psi_deg")
    if all(a in result.columns for a in angles):
        out.update(completion.path_change(*(result.column(a) for a in angles)))
    return out


def _controller_keys(result, metrics: dict) -> dict:
    """The keys of the controller's ``summary()`` besides ``neurons_final``; one that
    would replace a metric of the run is refused."""
    keys = {k: v for k, v in result.controller_summary.items() if k != "neurons_final"}
    clash = sorted(set(keys) & set(metrics))
    if clash:
        raise ConfigError(f"controller {result.controller}: summary() keys {clash} are "
                          "metrics of the run")
    return keys
