"""Maneuver completion: did the run fly the roll it was commanded (issue 32)?

Tracking errors alone cannot tell a controller that rolls slowly with little sideslip
from one that flies the command: a roll at 21 of the commanded 30 deg/s makes less
sideslip.  These keys measure the maneuver itself.

=============================== ================================================
key                             meaning
=============================== ================================================
roll_deg                        mu(T), the roll angle about the velocity vector
                                at the end, mu(t) = integral of mu_dot dt
                                (trapezoidal, from 0) [deg]
roll_cmd_deg                    mu_cmd(T), the same integral of the pilot's
                                commanded mu_dot (the scenario's, never a limited
                                one) [deg]
roll_lag_max_deg                max over t of |mu_cmd(t) - mu(t)|: the largest lag
                                (or lead) of the roll angle behind its command [deg]
roll_reached_frac               roll_deg / roll_cmd_deg; null if the command rolls
                                less than :data:`MIN_ROLL_DEG` in all
roll_flown                      |mu(T) - mu_cmd(T)| <= :data:`ROLL_TOLERANCE` x
                                max over t of |mu_cmd(t)|: the roll ends within
                                10 % of the largest roll commanded (a doublet's
                                peak; a one-way roll's angle).  Short or overshot
                                by more, it is false; null if no roll of
                                :data:`MIN_ROLL_DEG` is commanded
heading_change_deg              change of the flight path's track angle chi =
                                atan2(v_E, v_N) from the first frame to the last,
                                unwrapped [deg]
flight_path_change_deg          change of the flight-path angle gamma =
                                asin(-v_D / V) from the first frame to the last [deg]
=============================== ================================================

A run that does not fly its roll (``roll_flown`` false) beats no other run, however
small its errors (:func:`~nfc.campaign.compare.beats`).

The velocity direction comes from alpha, beta and the Euler angles through the
direction-cosine matrix, which stays continuous where the Euler angles jump (theta
near 90 deg): v_body = V [cos a cos b, sin b, sin a cos b], v_NED = C_bn^T v_body
(Stevens, Lewis & Johnson 2016, Aircraft Control and Simulation, 3rd ed., sec. 1.3).
"""
from __future__ import annotations

import math

import numpy as np
from scipy.integrate import cumulative_trapezoid

#: A command that rolls less than this in all [deg] has no completion to judge.
MIN_ROLL_DEG = 1.0
#: The share of the largest commanded roll within which the final roll must end.
ROLL_TOLERANCE = 0.1
#: The keys of :func:`completion`, in order.
KEYS = ("roll_deg", "roll_cmd_deg", "roll_lag_max_deg", "roll_reached_frac", "roll_flown",
        "heading_change_deg", "flight_path_change_deg")


def roll_angle(time_s: np.ndarray, mu_dot_dps: np.ndarray) -> np.ndarray:
    """mu(t) = integral of mu_dot from t_0 (trapezoidal) [deg]; 0 at the first frame."""
    return cumulative_trapezoid(np.asarray(mu_dot_dps, float), np.asarray(time_s, float),
                                initial=0.0)


def roll_completion(time_s: np.ndarray, mu_dot_dps: np.ndarray,
                    mu_dot_cmd_dps: np.ndarray) -> dict:
    """``roll_deg``, ``roll_cmd_deg``, ``roll_lag_max_deg``, ``roll_reached_frac`` and
    ``roll_flown`` (module docstring) of one run's measured and commanded mu_dot."""
    mu = roll_angle(time_s, mu_dot_dps)
    mu_cmd = roll_angle(time_s, mu_dot_cmd_dps)
    peak = float(np.max(np.abs(mu_cmd)))
    rolled = peak >= MIN_ROLL_DEG
    final, final_cmd = float(mu[-1]), float(mu_cmd[-1])
    return {"roll_deg": final, "roll_cmd_deg": final_cmd,
            "roll_lag_max_deg": float(np.max(np.abs(mu_cmd - mu))),
            "roll_reached_frac": final / final_cmd if abs(final_cmd) >= MIN_ROLL_DEG else None,
            "roll_flown": bool(abs(final - final_cmd) <= ROLL_TOLERANCE * peak) if rolled
            else None}


def velocity_direction(alpha_deg, beta_deg, phi_deg, theta_deg, psi_deg
                       ) -> tuple[np.ndarray, np.ndarray]:
    """(chi, gamma) [rad]: the track angle atan2(v_E, v_N) and the flight-path angle
    asin(-v_D / V) of the velocity, from the aerodynamic and Euler angles [deg]."""
    a, b, phi, theta, psi = (np.radians(np.asarray(x, float))
                             for x in (alpha_deg, beta_deg, phi_deg, theta_deg, psi_deg))
    u, v, w = np.cos(a) * np.cos(b), np.sin(b), np.sin(a) * np.cos(b)
    cf, sf, ct, st, cp, sp = np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta), \
        np.cos(psi), np.sin(psi)
    # rows of C_bn^T (body to north, east, down)
    north = ct * cp * u + (sf * st * cp - cf * sp) * v + (cf * st * cp + sf * sp) * w
    east = ct * sp * u + (sf * st * sp + cf * cp) * v + (cf * st * sp - sf * cp) * w
    down = -st * u + sf * ct * v + cf * ct * w
    return np.arctan2(east, north), np.arcsin(np.clip(-down, -1.0, 1.0))


def path_change(alpha_deg, beta_deg, phi_deg, theta_deg, psi_deg) -> dict:
    """``heading_change_deg`` and ``flight_path_change_deg`` (module docstring)."""
    chi, gamma = velocity_direction(alpha_deg, beta_deg, phi_deg, theta_deg, psi_deg)
    chi = np.unwrap(chi)
    return {"heading_change_deg": math.degrees(chi[-1] - chi[0]),
            "flight_path_change_deg": math.degrees(gamma[-1] - gamma[0])}
