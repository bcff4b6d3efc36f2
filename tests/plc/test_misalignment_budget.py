"""FB_MisalignmentBudget: the dxi_ref bounds from the present forces (brief 2), for the split
of FB_ControlLogic (each piston moves by half of dxi_ref, in opposite directions)."""
from __future__ import annotations

import math

import pytest

K_N_PER_MM = 55000.0  # brief 3.4
SECTION_MM2 = 450.0 * 0.8
BENDING_MPA, PROOF_MPA, MARGIN_MPA = 189.0, 440.0, 10.0
EDGE_MIN_MPA = 15.0  # ST_BenchParameters.EdgeMinStress_MPa
THRUST_BUDGET_N = 63000.0  # what FB_SupplyEstimate gives near 140 bar
RHO = 7800.0
MAX_RPM = 795.8


def centrifugal_mpa(rpm: float) -> float:
    v = rpm / 60.0 * math.pi * 1.0
    return RHO * v * v / 1e6


def expected_limit(f_own: float, f_other: float, rpm: float, budget_n: float = THRUST_BUDGET_N) -> float:
    """The belt law by hand: a dxi_ref d moves the advancing thrust by K d / 12 and the edges by K d / 4."""
    thrust = 12.0 * (budget_n - f_own) / K_N_PER_MM
    allowance = (PROOF_MPA - MARGIN_MPA - BENDING_MPA - centrifugal_mpa(rpm)) * SECTION_MM2
    stress = 4.0 * (allowance - (2.0 * f_own - f_other)) / K_N_PER_MM
    taut = 4.0 * ((2.0 * f_other - f_own) - EDGE_MIN_MPA * SECTION_MM2) / K_N_PER_MM
    return min(4.0, max(0.0, min(thrust, stress, taut)))


def run(units, **inputs):
    base = dict(ForcesValid=True, XiMinExt_mm=31.0, XiMinInt_mm=35.0, PositionExt_mm=31.0, PositionInt_mm=35.0,
                ThrustBudget_N=THRUST_BUDGET_N)
    base.update(inputs)
    return units.last("budget", **base)


def test_stress_at_the_design_point(units):
    out = run(units, ForceExt_N=40000.0, ForceInt_N=40000.0, Speed_rpm=MAX_RPM)
    assert centrifugal_mpa(MAX_RPM) == pytest.approx(14.0, abs=0.5)  # brief 2: 14 MPa at 150 km/h
    assert out["CentrifugalStress_MPa"] == pytest.approx(centrifugal_mpa(MAX_RPM), rel=1e-4)
    # 110 MPa of tight-side stress at 40 kN per actuator (brief 2)
    assert out["StressExt_MPa"] - BENDING_MPA - out["CentrifugalStress_MPa"] == pytest.approx(111.1, abs=0.2)


def test_at_the_preload_the_taut_edge_binds_first(units):
    """40/40 kN at 150 km/h: thrust 4.9 mm, stress 3.4 mm, the retreating edge's 15 MPa at 2.5 mm."""
    out = run(units, ForceExt_N=40000.0, ForceInt_N=40000.0, Speed_rpm=MAX_RPM)
    assert out["LimitPositive_mm"] == pytest.approx(expected_limit(40000.0, 40000.0, MAX_RPM), abs=1e-3)
    assert out["LimitPositive_mm"] == pytest.approx(4.0 * (40000.0 - 5400.0) / K_N_PER_MM, abs=1e-3)
    assert out["LimitNegative_mm"] == pytest.approx(out["LimitPositive_mm"], abs=1e-4)
    assert 1.9 < out["LimitPositive_mm"] < 4.0, "the set's largest misalignment fits, the 4 mm is never reached"


def test_budget_is_the_same_wherever_the_misalignment_already_is(units):
    """Present forces minus the present travels' share: the bound on dxi_ref does not move with dxi_ref."""
    base = run(units, ForceExt_N=40000.0, ForceInt_N=40000.0, Speed_rpm=MAX_RPM)
    dxi = 1.2  # the split: ext +0.6 mm, int -0.6 mm
    shift = K_N_PER_MM * dxi / 12.0
    moved = run(units, ForceExt_N=40000.0 + shift, ForceInt_N=40000.0 - shift, PositionExt_mm=31.0 + dxi / 2.0,
                PositionInt_mm=35.0 - dxi / 2.0, Speed_rpm=MAX_RPM)
    assert moved["LimitPositive_mm"] == pytest.approx(base["LimitPositive_mm"], abs=1e-3)
    assert moved["LimitNegative_mm"] == pytest.approx(base["LimitNegative_mm"], abs=1e-3)


def test_low_supply_lowers_the_thrust_bound(units):
    """At 115 bar FB_SupplyEstimate gives about 51.6 kN: the thrust binds before the taut edge."""
    low = run(units, ForceExt_N=46000.0, ForceInt_N=40000.0, Speed_rpm=MAX_RPM, ThrustBudget_N=51600.0)
    assert low["LimitPositive_mm"] == pytest.approx(expected_limit(46000.0, 40000.0, MAX_RPM, 51600.0), abs=1e-3)
    assert low["LimitPositive_mm"] == pytest.approx(12.0 * (51600.0 - 46000.0) / K_N_PER_MM, abs=1e-3)


def test_stress_budget_binds_at_speed_and_shrinks_with_it(units):
    slow = run(units, ForceExt_N=52000.0, ForceInt_N=40000.0, Speed_rpm=100.0, ThrustBudget_N=68000.0)
    fast = run(units, ForceExt_N=52000.0, ForceInt_N=40000.0, Speed_rpm=MAX_RPM, ThrustBudget_N=68000.0)
    assert fast["LimitPositive_mm"] < slow["LimitPositive_mm"]
    assert fast["LimitPositive_mm"] == pytest.approx(expected_limit(52000.0, 40000.0, MAX_RPM, 68000.0), abs=1e-3)


def test_no_budget_left_gives_zero_and_invalid_forces_keep_the_last(units):
    over = run(units, ForceExt_N=64000.0, ForceInt_N=40000.0, Speed_rpm=MAX_RPM)
    assert over["LimitPositive_mm"] == 0.0
    assert over["LimitNegative_mm"] > 0.0
    held = run(units, ForceExt_N=0.0, ForceInt_N=0.0, ForcesValid=False)
    assert held["LimitPositive_mm"] == 0.0 and held["LimitNegative_mm"] == over["LimitNegative_mm"]
