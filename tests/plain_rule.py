"""The GRBFN with Eq. 32-34 alone, for tests of the rule itself: its two options beyond
the paper (the normalised step and e-modification) off whatever the defaults are, so that
each test checks the rule it names (the options have tests of their own)."""
from __future__ import annotations

from nfc.control.rbf import GrowingRBFN as _GrowingRBFN

PLAIN = {"normalization": 0.0, "e_modification": 0.0}


def GrowingRBFN(**kwargs) -> _GrowingRBFN:  # noqa: N802 - stands in for the class
    return _GrowingRBFN(**{**PLAIN, **kwargs})
