"""FB_SupplyEstimate (the supply the cylinders reach, the thrust budget) and FB_DriveSpeedLimit
(learning speed, held speed, refusal)."""
from __future__ import annotations

import math

import numpy as np
import pytest

AREA_UP_CM2, AREA_DW_CM2 = 50.265, 40.087  # ST_BenchParameters (brief 3.1)
TANK_BAR = 1.0
USE_FRACTION = 0.9
CEILING_N = 68000.0
RPM_PER_KM_H = 60.0 / (3.6 * math.pi * 1.0)
LEARN_RPM = 12.0 * RPM_PER_KM_H


def stall_n(supply_bar: float) -> float:
    return (supply_bar * AREA_UP_CM2 - TANK_BAR * AREA_DW_CM2) * 10.0


def test_supply_from_the_chamber_pressure_sum(units):
    """Held near null, p_up + p_dw = supply + tank (brief 3.3): 115 bar gives a 0.9 x stall thrust budget."""
    out = units.run("supply", 20000, PressureUpExt_bar=84.0, PressureDwExt_bar=32.0, PressureUpInt_bar=70.0,
                    PressureDwInt_bar=44.0, ExtConnected=True, IntConnected=True)
    assert out["Valid"].all()
    assert out["Supply_bar"][-1] == pytest.approx(115.0, abs=1e-3), "the larger sum, less the tank"
    assert out["StallThrust_N"][-1] == pytest.approx(stall_n(115.0), rel=1e-5)
    assert out["ThrustBudget_N"][-1] == pytest.approx(USE_FRACTION * stall_n(115.0), rel=1e-5)


def test_high_supply_is_capped_and_a_locked_side_is_not_read(units):
    out = units.run("supply", 20000, PressureUpExt_bar=120.0, PressureDwExt_bar=41.0, ExtConnected=True,
                    PressureUpInt_bar=250.0, PressureDwInt_bar=250.0, IntConnected=False)
    assert out["Supply_bar"][-1] == pytest.approx(160.0, abs=1e-3), "trapped pressures of a locked side ignored"
    assert out["ThrustBudget_N"][-1] == pytest.approx(CEILING_N, abs=1e-3)


def test_no_estimate_gives_no_budget(units):
    out = units.run("supply", 10, ExtConnected=False, IntConnected=False, PressureUpExt_bar=100.0)
    assert not out["Valid"].any() and np.all(out["ThrustBudget_N"] == 0.0)


def test_the_estimate_filters_a_moving_valve_over_seconds(units):
    units.run("supply", 20000, PressureUpExt_bar=100.0, PressureDwExt_bar=41.0, ExtConnected=True,
              IntConnected=False)
    out = units.run("supply", 100, PressureUpExt_bar=60.0, PressureDwExt_bar=20.0)  # 0.1 s of a fast stroke
    assert out["Supply_bar"][-1] == pytest.approx(140.0, abs=3.0)


def run_limit(units, scans=10, **inputs):
    base = dict(Tensioned=True, Reset=False, Learned=True, Running=True, Saturated=False, OutOfReach=False,
                BeltError_mm=0.0, Speed_rpm=700.0)
    base.update(inputs)
    return units.run("speedlimit", scans, **base)


def test_learning_holds_the_drive_at_the_learning_speed(units):
    out = run_limit(units, Learned=False, Speed_rpm=30.0)
    assert out["Learning"].all() and out["Limit_rpm"][-1] == pytest.approx(LEARN_RPM, rel=1e-5)
    free = run_limit(units, Learned=True)
    assert not free["Learning"].any() and free["Limit_rpm"][-1] == 1000.0


def test_at_the_budget_the_speed_is_held_until_the_belt_is_back(units):
    run_limit(units, Saturated=True, BeltError_mm=0.6, Speed_rpm=500.0)
    held = run_limit(units, Saturated=True, BeltError_mm=0.6, Speed_rpm=520.0)
    assert held["Holding"].all() and held["Limit_rpm"][-1] == pytest.approx(500.0), "the speed at entry"
    still = run_limit(units, Saturated=False, BeltError_mm=0.4, Speed_rpm=500.0)
    assert still["Holding"].all(), "released only within 0.25 mm"
    back = run_limit(units, Saturated=False, BeltError_mm=0.2, Speed_rpm=500.0)
    assert not back["Holding"].any() and back["Limit_rpm"][-1] == 1000.0


@pytest.mark.parametrize("learned, error_mm", [(True, 1.1), (False, 0.6)])
def test_out_of_reach_stops_the_drive_until_a_reset(units, learned, error_mm):
    out = run_limit(units, Learned=learned, Saturated=True, BeltError_mm=error_mm)
    assert out["Refused"].all() and out["Limit_rpm"][-1] == 0.0
    calm = run_limit(units, Learned=learned, Saturated=False, BeltError_mm=0.0)
    assert calm["Refused"].all(), "a refusal stays"
    reset = run_limit(units, Learned=learned, Reset=True)
    assert not reset["Refused"].any()


def test_a_learned_point_outside_the_budget_is_refused_at_once(units):
    out = run_limit(units, scans=1, OutOfReach=True, Speed_rpm=0.0)
    assert out["Refused"][0] and out["Limit_rpm"][0] == 0.0


def test_not_tensioned_gives_zero(units):
    out = run_limit(units, Tensioned=False)
    assert np.all(out["Limit_rpm"] == 0.0) and not out["Learning"].any()
