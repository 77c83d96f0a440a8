"""nfc.units: the time of a frame (issue 34)."""
from __future__ import annotations

import numpy as np

from nfc.units import frame_time_s


def test_issue34_frame_times_are_k_over_the_integer_frame_rate():
    k = np.arange(2001)
    times = frame_time_s(k, 0.01)
    assert np.array_equal(times, k / 100)
    assert frame_time_s(35, 0.01) == 0.35 and 35 * 0.01 != 0.35
    assert [repr(float(t)) for t in times[:40:5]] == ["0.0", "0.05", "0.1", "0.15", "0.2",
                                                      "0.25", "0.3", "0.35"]
    assert frame_time_s(3, 0.02) == 0.06


def test_issue34_a_frame_time_without_an_integer_rate_is_k_dt():
    assert frame_time_s(3, 0.3) == 3 * 0.3
