"""Metrics of a run: the keys of every ``summary.json``.

========================== =====================================================
key                        meaning
========================== =====================================================
scenario, aircraft         names
controller                 none, p, rbf, grbf (``_linear``: on the linear model)
complete                   false if the run stopped early (``stop_reason`` says why)
diverged                   true if it stopped early (left the data's range or a state
                           became non-finite)
alpha_rms_err_deg          RMS of alpha - alpha_cmd over the run [deg]
alpha_max_err_deg          max |alpha - alpha_cmd| [deg]
mu_dot_rms_err_dps         RMS of mu_dot - mu_dot_cmd [deg/s]
mu_dot_max_err_dps         max |mu_dot - mu_dot_cmd| [deg/s]
beta_rms_err_deg           RMS of beta - beta_cmd [deg]
beta_max_abs_deg           max |beta| [deg]
neurons_final              hidden units at the end (0 without a network)
<s>_max_abs_deg            max |deflection| of surface s (elevator, aileron, rudder)
<s>_position_limit_frac    fraction of frames with s at a position limit
<s>_rate_limit_frac        fraction of frames with s moving at its rate limit
<s>_limit_frac             fraction of frames at a position or a rate limit
sim_time_s                 simulated time [s]
frames                     rows of the time series
wall_time_s                wall-clock time of the run [s]
========================== =====================================================

Tracking metrics are ``null`` for a run without commands.
"""
from __future__ import annotations

import math

import numpy as np

from ..plant.profile import SURFACE_NAMES as SURFACES

# A surface is "at" a limit within these tolerances (JSBSim clips exactly).
_POSITION_TOL_DEG = 1e-6
_RATE_TOL = 1e-6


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
        "neurons_final": int(result.info.get("neurons_final", 0)),
    }
    dt = float(t[1] - t[0]) if len(t) > 1 else 0.0
    for s in SURFACES:
        lim, rate = limits.get(s, ((-math.inf, math.inf), None))
        for key, value in surface_limits(result.column(f"{s}_deg"), dt, lim, rate).items():
            out[f"{s}_{key}"] = value
    out.update({"sim_time_s": float(t[-1]), "frames": int(len(t)),
                "wall_time_s": float(result.wall_time_s)})
    return out
