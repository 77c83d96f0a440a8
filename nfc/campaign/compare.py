"""Comparing two runs of the same case: who failed, who flew the command, who won.

The ranking is lexicographic, as a flight-test engineer judges a maneuver (issue 32):
first whether the command was **flown** (the run completed and, where a roll was
commanded, ended within 10 % of it: ``roll_flown`` of :mod:`nfc.campaign.completion`),
then **stability** (:func:`failed`), then **accuracy** (every tracking metric of
:data:`METRICS` smaller).  A run that does not fly its roll beats nothing, however small
its sideslip; a run that flies it beats one that does not.  :func:`beats_on` is accuracy
alone, for the per-metric columns of the tables, still refusing a run that did not fly.

A *failure* of a run against a baseline that flew the case to its end without being
flagged ``unstable`` (:func:`failed`; "where the baseline completes"): the run did not
complete, was flagged ``unstable`` (:mod:`nfc.campaign.metrics`), departed at any time
where the baseline did not (an alpha error or a sideslip beyond :data:`EXCURSION_FACTOR`
times the metrics' departure bound, 10 deg: ``unstable`` judges the final seconds only,
and a deep stall recovered from is still a departure), commanded a surface beyond a
stop in more than :data:`MAX_CMD_LIMIT_FRAC` of its frames, or faster than its rate
limit in more than that fraction *and* than the baseline did (a baseline's own steps
ask for more than the rate limit in many doublets).
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence

from .metrics import DEPARTURE_FACTOR, ERROR_THRESHOLDS

#: The tracking metrics a win is judged on: alpha RMS error [deg], mu_dot RMS error
#: [deg/s], max |beta| [deg].
METRICS = ("alpha_rms_err_deg", "mu_dot_rms_err_dps", "beta_max_abs_deg")
#: Fraction of frames commanded beyond a stop, or faster than a rate limit (and than the
#: baseline), above which a run fails (issue 10).
MAX_CMD_LIMIT_FRAC = 0.01
#: A departure during the run: a largest alpha or beta error beyond this many times the
#: departure bound of :mod:`nfc.campaign.metrics` (the beta command is 0 in every suite,
#: so max |beta| is its largest error).
EXCURSION_FACTOR = 2.0
EXCURSIONS = {column: EXCURSION_FACTOR * DEPARTURE_FACTOR * ERROR_THRESHOLDS[channel]
              for column, channel in (("alpha_max_err_deg", "alpha"),
                                      ("beta_max_abs_deg", "beta"))}
SURFACES = ("elevator", "aileron", "rudder")


def completed(row: Mapping) -> bool:
    """The run flew to its end (a sweep row's ``status`` ``ok``)."""
    return row.get("status") == "ok"


def flew(row: Mapping) -> bool:
    """The run completed and flew its roll (``roll_flown`` not false: true, or no roll
    commanded)."""
    return completed(row) and row.get("roll_flown") is not False


def failed(row: Mapping, baseline: Mapping) -> bool:
    """True if ``row`` fails where ``baseline`` completed, stable (module docstring)."""
    return failure(row, baseline) is not None


def failure(row: Mapping, baseline: Mapping) -> str | None:
    """Why ``row`` fails where ``baseline`` completed, stable, one line; None if it does
    not (:func:`failed`)."""
    if not completed(baseline) or baseline.get("unstable"):
        return None
    if not completed(row):
        return f"{row.get('status')}: {row.get('stop_reason') or row.get('error') or ''}"
    if row.get("unstable"):
        return f"unstable: {row.get('unstable_reason')}"
    for m, bound in EXCURSIONS.items():
        if float(row.get(m, 0.0)) > bound >= float(baseline.get(m, 0.0)):
            return f"departed: {m} {float(row[m]):.1f} > {bound:g}"
    for s in SURFACES:
        for kind, allowed in (("position", 0.0), ("rate", _frac(baseline, s, "rate"))):
            if _beyond(row, s, kind, allowed):
                return (f"{s} commanded beyond its {kind} limit in "
                        f"{100 * _frac(row, s, kind):.1f} % of the frames")
    return None


def _frac(row: Mapping, surface: str, kind: str) -> float:
    return float(row.get(f"{surface}_cmd_{kind}_limit_frac") or 0.0)


def _beyond(row: Mapping, surface: str, kind: str, allowed: float) -> bool:
    """``row`` commands ``surface`` beyond its ``kind`` limit in more frames than
    :data:`MAX_CMD_LIMIT_FRAC` and than the fraction ``allowed``."""
    return _frac(row, surface, kind) > max(MAX_CMD_LIMIT_FRAC, allowed)


def beats(row: Mapping, baseline: Mapping, metrics: Sequence[str] = METRICS) -> bool:
    """``row`` beats ``baseline`` on the same case: it flew the command and did not fail,
    and the baseline did not fly it, failed, or is worse on every one of ``metrics``."""
    if not flew(row) or failed(row, baseline):
        return False
    if not flew(baseline) or baseline.get("unstable"):
        return True
    return all(float(row[m]) < float(baseline[m]) for m in metrics)


def beats_on(row: Mapping, baseline: Mapping, metrics: Sequence[str] = METRICS) -> bool:
    """``row`` flew the command, did not fail, and is smaller than ``baseline`` on every
    one of ``metrics`` (both completed): accuracy alone, whether or not the baseline flew."""
    if not flew(row) or failed(row, baseline) or not completed(baseline):
        return False
    return all(float(row[m]) < float(baseline[m]) for m in metrics)
