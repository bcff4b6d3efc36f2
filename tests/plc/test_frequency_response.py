"""The discrete controllers, measured on the running compiled ST, against the continuous
ones of the brief (section 4): within 0.5 dB and 5 deg, the controller alone (its input
and output in the same scan, no sample delay).

Position controller Gc_xi over 0.1..50 Hz; centring controller Gc_eta (with its 1/n
schedule at 150 km/h) over 0.001..1 Hz. Each frequency is a sine, demodulated over
whole periods after the sections' transient (tools.design.reference)."""
from __future__ import annotations

import numpy as np

from tools.design.discretize import centring_design, position_design
from tools.design.models import centring_controller_at_1rpm, position_controller
from tools.design.reference import measure_frequency_response

PERIOD_S = 1e-3
GAIN_TOLERANCE_DB = 0.5
PHASE_TOLERANCE_DEG = 5.0
POSITION_FREQUENCIES_HZ = np.geomspace(0.1, 50.0, 10)
CENTRING_FREQUENCIES_HZ = np.geomspace(0.001, 1.0, 7)
SPEED_RPM = 795.8  # 150 km/h
POSITION_MM = 10.0  # inside the controller's plausible range
POSITION_AMPLITUDE_MM = 0.2  # keeps the command inside +-30 % at 0.1 Hz
CENTRE_MM = 13.0
CENTRING_AMPLITUDE_MM = 0.1  # keeps dxi_ref inside +-4 mm at 1 mHz (A/(omega n) = 10 mm per mm there)


def compare(measured, continuous: np.ndarray) -> tuple[float, float]:
    ratio = measured.response / continuous
    gain_db = float(np.max(np.abs(20.0 * np.log10(np.abs(ratio)))))
    phase_deg = float(np.max(np.abs(np.degrees(np.angle(ratio)))))
    return gain_db, phase_deg


def test_position_controller_matches_the_continuous_design(unit_harness):
    harness = unit_harness("position")

    def run(error: np.ndarray) -> np.ndarray:
        return harness.run("position", len(error), Enable=True, Reference_mm=POSITION_MM + error,
                           Position_mm=POSITION_MM)["Command_pct"]

    measured = measure_frequency_response(run, POSITION_FREQUENCIES_HZ, PERIOD_S, settle_s=0.2,
                                          amplitude=POSITION_AMPLITUDE_MM, reset=harness.reset)
    gain_db, phase_deg = compare(measured, position_controller()(1j * measured.omega_rad_s))
    assert gain_db < GAIN_TOLERANCE_DB and phase_deg < PHASE_TOLERANCE_DEG, (gain_db, phase_deg)
    # and the ST is exactly the design's recursion (REAL coefficients)
    exact = position_design().frequency_response(measured.omega_rad_s)
    np.testing.assert_allclose(measured.response, exact, rtol=1e-3)


def test_centring_controller_matches_the_continuous_design(unit_harness):
    harness = unit_harness("centring")

    def run(error: np.ndarray) -> np.ndarray:
        return harness.run("centring", len(error), Enable=True, Hold=False, Preset=False, Reference_mm=CENTRE_MM,
                           Position_mm=CENTRE_MM - error, Speed_rpm=SPEED_RPM, LimitPositive_mm=4.0,
                           LimitNegative_mm=4.0)["DxiRef_mm"]

    measured = measure_frequency_response(run, CENTRING_FREQUENCIES_HZ, PERIOD_S, settle_s=20.0,
                                          amplitude=CENTRING_AMPLITUDE_MM, min_periods=1, reset=harness.reset)
    continuous = centring_controller_at_1rpm()(1j * measured.omega_rad_s) / SPEED_RPM
    gain_db, phase_deg = compare(measured, continuous)
    assert gain_db < GAIN_TOLERANCE_DB and phase_deg < PHASE_TOLERANCE_DEG, (gain_db, phase_deg)
    exact = centring_design().frequency_response(measured.omega_rad_s) / SPEED_RPM
    np.testing.assert_allclose(measured.response, exact, rtol=1e-3)
