"""FB_RampGenerator (mm/s) and FB_ControlLogic (dxi_ref shared by both pistons)."""
from __future__ import annotations

import numpy as np
import pytest


def test_ramp_moves_at_its_rate_and_stops_on_the_target(units):
    out = units.run("ramp", 3000, Enable=True, Target_mm=5.0, Rate_mm_s=3.0, Initial_mm=1.0)
    ramp = out["Output_mm"]
    assert ramp[0] == pytest.approx(1.003, abs=1e-6), "starts from the initial value"
    slope = np.polyfit(np.arange(100, 1000) * 1e-3, ramp[100:1000], 1)[0]
    assert slope == pytest.approx(3.0, rel=1e-5)
    assert ramp[-1] == 5.0 and out["AtTarget"][-1]
    assert np.all(np.diff(ramp) >= 0.0) and ramp.max() == 5.0, "never past the target"


def test_ramp_follows_the_initial_value_while_disabled_and_engages_bumpless(units):
    units.run("ramp", 10, Enable=False, Initial_mm=7.5, Target_mm=0.0, Rate_mm_s=1.0)
    out = units.run("ramp", 2, Enable=True)
    assert out["Output_mm"][0] == pytest.approx(7.499, abs=1e-6)


def test_zero_rate_steps(units):
    out = units.run("ramp", 2, Enable=True, Initial_mm=0.0, Target_mm=12.0, Rate_mm_s=0.0)
    assert out["Output_mm"][0] == 12.0


def test_slow_ramp_keeps_its_speed_over_a_long_travel(units):
    """1 mm/s from 30 mm for 40 s: the LREAL state lands on the millimetre (a REAL sum would drift)."""
    out = units.run("ramp", 40000, Enable=True, Initial_mm=30.0, Target_mm=100.0, Rate_mm_s=1.0)
    assert out["Output_mm"][-1] == pytest.approx(70.0, abs=1e-4)


@pytest.mark.parametrize("dxi, ext, int_", [(0.0, 31.0, 35.0), (2.0, 32.0, 34.0), (-3.0, 29.5, 36.5),
                                            (4.0, 33.0, 33.0)])
def test_control_logic_moves_both_pistons_by_half_of_dxi(units, dxi, ext, int_):
    out = units.last("logic", DxiRef_mm=dxi, XiMinExt_mm=31.0, XiMinInt_mm=35.0)
    assert out["RefExt_mm"] == pytest.approx(ext) and out["RefInt_mm"] == pytest.approx(int_)
    assert out["RefExt_mm"] - out["RefInt_mm"] == pytest.approx(31.0 - 35.0 + dxi), "the misalignment moves by dxi"
    assert out["RefExt_mm"] + out["RefInt_mm"] == pytest.approx(66.0), "the sum, and so the total tension, stays"
