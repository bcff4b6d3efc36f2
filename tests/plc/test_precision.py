"""REAL or LREAL: each controller's precision, proven over 1 h of simulated running.

Centring: at 150 km/h and a dxi_ref near 2.9 mm, one scan adds
IntegratorGain * 2 e / n = 6.3e-8 mm per 0.001 mm of error to the
integrator (A = 50 rpm/s), while a REAL near 2.9 mm resolves 2.4e-7 mm: a
REAL integrator would not move for errors below about 0.004 mm, and the
reference filter's state (its pole within 5e-4 of 1) would stall a few
thousandths of a mm short of a new reference. The LREAL FB must integrate
them exactly.
Position: its increments are far above REAL's resolution; REAL suffices and
stays on the float64 law for the hour."""
from __future__ import annotations

import numpy as np
import pytest

from tools.design.discretize import centring_design
from tools.design.reference import CentringControllerReference, PositionControllerReference

HOUR_SCANS = 3_600_000
CHUNK = 360_000
SPEED_RPM = 795.8
ZERO_DRIFT_DXI_MM = 2.9
SMALL_ERROR_MM = 0.001  # below what a REAL integrator would see
INTEGRATOR_RPM_PER_S = centring_design().fractions.integrator_residue  # A of Gc_eta n = A/s + ...


class RealCentringLaw(CentringControllerReference):
    """The same law with REAL (float32) states and arithmetic: the alternative rejected."""

    dtype = np.float32


def test_lreal_centring_integrates_small_errors_for_an_hour(unit_harness):
    harness = unit_harness("centring")
    harness.run("centring", 1, Enable=True, Preset=True, PresetValue_mm=ZERO_DRIFT_DXI_MM, Hold=False,
                Reference_mm=13.0, Position_mm=13.0 - SMALL_ERROR_MM, Speed_rpm=SPEED_RPM, LimitPositive_mm=4.0,
                LimitNegative_mm=4.0)
    lreal, real = CentringControllerReference(), RealCentringLaw()
    for law in (lreal, real):
        law.state[0] = ZERO_DRIFT_DXI_MM
    error = np.full(CHUNK, np.float32(13.0) - np.float32(13.0 - SMALL_ERROR_MM), dtype=float)
    worst = 0.0
    for _ in range(HOUR_SCANS // CHUNK):
        compiled = harness.run("centring", CHUNK, Preset=False)["DxiRef_mm"]
        expected = lreal.run(error, SPEED_RPM)
        real.run(error, SPEED_RPM)
        worst = max(worst, float(np.max(np.abs(compiled - expected))))
    learned = expected[-1] - ZERO_DRIFT_DXI_MM
    assert learned == pytest.approx(INTEGRATOR_RPM_PER_S * 3600.0 * SMALL_ERROR_MM / SPEED_RPM, rel=0.05)
    assert worst < 1e-6, f"the compiled FB left the float64 law by {worst:.2e} mm within the hour"
    real_learned = real.integral_mm - ZERO_DRIFT_DXI_MM
    assert abs(real_learned) < 0.1 * learned, "a REAL integrator would have integrated the error too"


def test_real_position_controller_stays_on_the_float64_law_for_an_hour(unit_harness):
    harness = unit_harness("position")

    class Float64Law(PositionControllerReference):
        dtype = np.float64

    exact = Float64Law()
    t = np.arange(HOUR_SCANS) * 1e-3
    error = (0.02 * np.sin(2 * np.pi * 1.0 * t) + 0.005 * np.sin(2 * np.pi * 0.01 * t)).astype(np.float32)
    worst = 0.0
    for start in range(0, HOUR_SCANS, CHUNK):
        e = error[start:start + CHUNK]
        compiled = harness.run("position", len(e), Enable=True, Reference_mm=10.0 + e.astype(float),
                               Position_mm=10.0)["Command_pct"]
        expected = exact.run((np.float32(10.0) + e) - np.float32(10.0))
        worst = max(worst, float(np.max(np.abs(compiled - expected))))
    assert worst < 1e-4, f"REAL position controller {worst:.2e} % away from the float64 law"
