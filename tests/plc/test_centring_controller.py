"""FB_CentringController: the design's law in LREAL, the 1/n schedule ahead of the
states, frozen below the minimum centring speed, limits with anti-windup."""
from __future__ import annotations

import math

import numpy as np
import pytest

from tools.design.discretize import centring_design
from tools.design.reference import CentringControllerReference

MAX_RPM = 795.8  # 150 km/h (brief 1)
RPM_PER_KM_H = 60.0 / (3.6 * math.pi * 1.0)
START_RPM = 10.0 * RPM_PER_KM_H  # MIN_CENTRING_SPEED_KM_H
FREEZE_RPM = 9.5 * RPM_PER_KM_H  # FREEZE_SPEED_KM_H
WIDE = dict(LimitPositive_mm=4.0, LimitNegative_mm=4.0)
REAL_RESOLUTION_MM = 1e-6  # the output is a REAL of a few mm: 2.4e-7 mm per step


def run(units, scans, **inputs):
    base = dict(Enable=True, Hold=False, Preset=False, Reference_mm=13.0, **WIDE)
    base.update(inputs)
    return units.run("centring", scans, **base)


def test_matches_the_design_reference_scan_by_scan(units):
    rng = np.random.default_rng(7)
    n = 20000
    position = 13.0 + 0.3 * np.sin(np.arange(n) * 2e-3) + 0.05 * rng.standard_normal(n)
    speed = np.linspace(300.0, MAX_RPM, n)
    out = run(units, n, Position_mm=position.astype(np.float32), Speed_rpm=speed.astype(np.float32))
    reference = CentringControllerReference()
    expected = reference.run(13.0 - position.astype(np.float32).astype(float), speed.astype(np.float32))
    np.testing.assert_allclose(out["DxiRef_mm"], expected, atol=REAL_RESOLUTION_MM)
    assert out["Running"].all()


def test_what_the_integrator_learned_survives_a_speed_change(units):
    """The schedule acts ahead of the integrator: halving the speed leaves dxi_ref where it was."""
    run(units, 30000, Position_mm=12.8, Speed_rpm=200.0)  # 0.2 mm error: the integrator learns
    settled = run(units, 20000, Position_mm=13.0)  # zero error: the sections decay, the integral stays
    learned = settled["DxiRef_mm"][-1]
    a = centring_design().fractions.integrator_residue
    assert learned == pytest.approx(a / 200.0 * 0.2 * 30.0, rel=0.05), "A/n * error * time"
    change = run(units, 1000, Position_mm=13.0, Speed_rpm=100.0)["DxiRef_mm"]
    assert np.max(np.abs(change - learned)) < 1e-4, "a speed change with no error must not move dxi_ref"


def test_frozen_below_the_minimum_speed_with_hysteresis(units):
    run(units, 5000, Position_mm=12.8, Speed_rpm=MAX_RPM)
    slow = run(units, 2000, Position_mm=12.0, Speed_rpm=FREEZE_RPM - 0.5)
    assert not slow["Running"].any()
    assert np.ptp(slow["DxiRef_mm"]) == 0.0, "states and output held while frozen"
    restart = run(units, 100, Speed_rpm=START_RPM - 0.5)
    assert not restart["Running"].any(), "between the two thresholds a frozen controller stays frozen"
    running = run(units, 100, Speed_rpm=START_RPM + 0.1)
    assert running["Running"].all()
    still = run(units, 100, Speed_rpm=(START_RPM + FREEZE_RPM) / 2.0)
    assert still["Running"].all(), "and a running one keeps running"
    assert START_RPM == pytest.approx(53.05, abs=0.01)


def test_reverse_gear_keeps_the_loop_sign(units):
    forward = run(units, 2000, Position_mm=12.9, Speed_rpm=400.0)["DxiRef_mm"][-1]
    units.reset()
    reverse = run(units, 2000, Position_mm=12.9, Speed_rpm=-400.0)["DxiRef_mm"][-1]
    assert forward > 0.0 and reverse == pytest.approx(-forward, rel=1e-6)


def test_limits_bind_with_anti_windup(units):
    limits = dict(LimitPositive_mm=1.0, LimitNegative_mm=0.5)
    out = run(units, 60000, Position_mm=12.0, Speed_rpm=START_RPM + 1.0, **limits)
    assert out["DxiRef_mm"][-1] == pytest.approx(1.0, abs=1e-6) and out["Saturated"][-1]
    # the error reverses: with the integrator clamped the output leaves the limit at once
    back = run(units, 3000, Position_mm=14.0, **limits)
    leaves = int(np.argmax(back["DxiRef_mm"] < 0.999))
    assert leaves < 500, f"left the limit only after {leaves} ms: wound up"
    low = run(units, 60000, Position_mm=14.0, **limits)
    assert low["DxiRef_mm"][-1] == pytest.approx(-0.5, abs=1e-6)


def test_misalignment_never_beyond_4_mm(units):
    out = run(units, 60000, Position_mm=10.0, Speed_rpm=START_RPM + 1.0, LimitPositive_mm=10.0,
              LimitNegative_mm=10.0)
    assert out["DxiRef_mm"].max() == pytest.approx(4.0, abs=1e-6)


def test_preset_hold_and_disable(units):
    preset = run(units, 1, Preset=True, PresetValue_mm=2.9, Position_mm=13.0, Speed_rpm=0.0)
    assert preset["DxiRef_mm"][0] == pytest.approx(2.9, abs=1e-6)
    held = run(units, 1000, Hold=True, Position_mm=12.0, Speed_rpm=MAX_RPM)
    assert np.all(held["DxiRef_mm"] == preset["DxiRef_mm"][0]) and not held["Running"].any()
    running = run(units, 1000, Hold=False, Position_mm=13.0)
    assert running["DxiRef_mm"][-1] == pytest.approx(2.9, abs=1e-5), "zero error: the preset integral stays"
    off = run(units, 1, Enable=False)
    assert off["DxiRef_mm"][0] == 0.0
