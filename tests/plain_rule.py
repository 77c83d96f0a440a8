"""The GRBFN with Eq. 32-34 alone, for tests of the rule itself: the robust options the
defaults switch on (issue 10) off, so that each test checks the rule it names (the
options have tests of their own)."""
from __future__ import annotations

from nfc.control.rbf import GrowingRBFN as _GrowingRBFN

PLAIN = {"normalization": 0.0, "leakage": 0.0, "e_modification": 0.0, "leakage_onset": 0.0,
         "dead_zone_p": 0.0, "dead_zone_leakage": 0.0,
         "trim_anchor": False}


def GrowingRBFN(**kwargs) -> _GrowingRBFN:  # noqa: N802 - stands in for the class
    return _GrowingRBFN(**{**PLAIN, **kwargs})
