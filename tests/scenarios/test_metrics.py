"""Step metrics: the settling band and the sensor's count."""
from __future__ import annotations

import math

import numpy as np
import pytest

from sil.metrics import SETTLING_BAND, step_metrics

COUNT_MM = 0.01  # the position transducer's count
STEP_MM = 0.4  # its 5 % band is two counts
PARK_S = 0.07


def _parked(short_of_band_mm: float) -> tuple[np.ndarray, np.ndarray]:
    """A 0.4 mm step from 10 mm, moving linearly to a point short of the band's edge, then stuck."""
    t = np.arange(0.0, 0.5, 1e-3)
    final = STEP_MM * (1.0 - SETTLING_BAND) - short_of_band_mm
    return t, 10.0 + np.minimum(t / PARK_S, 1.0) * final


def test_a_fraction_of_a_count_outside_the_band_settles_when_the_count_is_given():
    t, y = _parked(0.3 * COUNT_MM)
    assert math.isinf(step_metrics(t, y, 0.0, 10.0, 10.0 + STEP_MM, 0.1).settling_time_5pct_s)
    settled = step_metrics(t, y, 0.0, 10.0, 10.0 + STEP_MM, 0.1, COUNT_MM).settling_time_5pct_s
    assert settled == pytest.approx(PARK_S, abs=3e-3)


def test_a_whole_count_outside_the_band_never_settles():
    t, y = _parked(1.0 * COUNT_MM)
    assert math.isinf(step_metrics(t, y, 0.0, 10.0, 10.0 + STEP_MM, 0.1, COUNT_MM).settling_time_5pct_s)


def test_a_negative_resolution_is_refused():
    t, y = _parked(0.0)
    with pytest.raises(ValueError, match="resolution"):
        step_metrics(t, y, 0.0, 10.0, 10.0 + STEP_MM, 0.1, -COUNT_MM)
