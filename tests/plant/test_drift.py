"""Belt lateral drift (brief 3.5) as the micrometer shows it."""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from sil.errors import ConfigurationError
from sil.plant import PlantParams, drift_per_turn_mm, robust_params
from sil.plant.params import DRIFT_FRAMES, P_DRIFT_FRAME_MM, P_DRIFT_ZERO_MM, params_from_dict, to_vector
from sil.plant.calibration import BENCH_DRIFT, drift_experiment, fit_drift_line
from sil.plant.equilibrium import positions_for_thrust, tensioned_state
from sil.plant.model import X_DRV_REFERENCE, X_OMEGA

from .conftest import inputs, run

IMPOSED_MM = (-2.0, -1.0, 0.0, 1.0, 2.0, 3.0)


def test_bench_table_gives_the_briefs_line():
    slope, zero = fit_drift_line(BENCH_DRIFT)
    assert slope == pytest.approx(0.878, abs=5e-4) and zero == pytest.approx(1.455, abs=5e-3)


def test_drift_law_per_turn():
    # 0.0146 mm/s per mm per rpm = 0.876 mm per turn per mm; zero at the structural misalignment
    assert drift_per_turn_mm(1.45, 300.0) == pytest.approx(0.0, abs=1e-12)
    assert drift_per_turn_mm(2.45, 300.0) - drift_per_turn_mm(1.45, 300.0) == pytest.approx(
        1.56 * 2 * math.pi * 0.5 / 5.6, rel=1e-9)
    assert drift_per_turn_mm(2.45, 300.0) == pytest.approx(drift_per_turn_mm(2.45, 795.8))


def test_drift_fitted_from_the_micrometer_reproduces_the_bench():
    points = drift_experiment(PlantParams(), IMPOSED_MM, speed_rpm=200.0, seed=7)
    slope, zero = fit_drift_line(points)
    assert slope == pytest.approx(0.878, rel=0.05)
    assert zero == pytest.approx(1.455, abs=0.15)


def test_drift_follows_the_robust_sets_misalignment():
    params = robust_params()
    slope, zero = fit_drift_line(drift_experiment(params, IMPOSED_MM, speed_rpm=300.0, seed=3))
    assert zero == pytest.approx(params.belt.structural_misalignment_mm, abs=0.15)
    assert slope == pytest.approx(0.875, rel=0.05)


def test_ripple_waveform_has_the_briefs_amplitude():
    from sil.plant.params import ripple_waveform_mm

    sensors = PlantParams().sensors
    wave = ripple_waveform_mm(sensors, np.linspace(0.0, 1.0, 100_001))
    assert np.ptp(wave) == pytest.approx(sensors.ripple_peak_to_peak_mm, rel=1e-4)
    assert 0.4 <= sensors.ripple_peak_to_peak_mm <= 0.5
    assert wave[0] == pytest.approx(wave[-1], abs=1e-12), "periodic over one belt revolution"


def test_micrometer_ripple_repeats_once_per_belt_revolution():
    params = PlantParams()
    belt = params.belt
    rpm = 150.0 / 3.6 / belt.roller_radius_m * 60.0 / (2.0 * math.pi)
    pos = positions_for_thrust(params, 40e3, 40e3)
    # hold the belt straight: each piston the same travel past its contact, plus the misalignment
    x, _ = tensioned_state(params, pos[0] + 0.5 * belt.structural_misalignment_mm,
                           pos[1] - 0.5 * belt.structural_misalignment_mm)
    x[X_OMEGA] = x[X_DRV_REFERENCE] = rpm * 2.0 * math.pi / 60.0
    u = inputs(lock_ext=1.0, lock_int=1.0, drive_enable=1.0, roller_speed_ref_rpm=rpm)
    out = run(params, x, u, 4.0, names=("belt_lateral_measured_mm", "belt_lateral_mm", "belt_speed_km_h"))
    reading, true = out["belt_lateral_measured_mm"], out["belt_lateral_mm"]
    assert np.ptp(true) < 0.01, "straight belt, no drift"
    assert np.allclose(reading / 0.2, np.round(reading / 0.2), atol=1e-9), "0.2 mm resolution"
    ripple = reading - true
    assert 0.4 <= np.ptp(ripple) <= 0.5 + 2 * 0.2, "0.4..0.5 mm peak to peak, plus a count each side"
    spectrum = np.abs(np.fft.rfft(ripple - ripple.mean()))
    peak_hz = np.fft.rfftfreq(ripple.size, 1e-3)[np.argmax(spectrum)]
    expected_hz = 150.0 / 3.6 / belt.length_m  # brief: about 7.4 Hz at 150 km/h
    assert peak_hz == pytest.approx(expected_hz, abs=0.3)
    assert out["belt_speed_km_h"][-1] == pytest.approx(150.0, rel=1e-3)


# -- the drift law's frame (belt.drift_frame) ---------------------------------------------------------
def _frame(frame: str, **belt) -> PlantParams:
    base = PlantParams()
    return replace(base, belt=replace(base.belt, drift_frame=frame, **belt))


def test_contact_frame_is_the_default_and_measures_past_each_contact():
    from sil.plant.belt import drift_rate_mm_s, misalignment_mm

    belt = PlantParams().belt
    assert belt.drift_frame == "contact"
    p = to_vector(PlantParams())
    pos_e, pos_i = (belt.contact_ext_mm + 2.5) * 1e-3, (belt.contact_int_mm + 1.0) * 1e-3
    assert misalignment_mm(p, pos_e, pos_i) == pytest.approx(1.5, abs=1e-9)
    omega = 20.0
    expected = 1.56 * 0.5 / 5.6 * (1.5 - belt.structural_misalignment_mm) * omega
    assert drift_rate_mm_s(p, pos_e, pos_i, omega) == pytest.approx(expected, rel=1e-9)
    # force-balanced (equal travels past contact): straight only by the structural misalignment
    balanced_e, balanced_i = (belt.contact_ext_mm + 2.0) * 1e-3, (belt.contact_int_mm + 2.0) * 1e-3
    assert misalignment_mm(p, balanced_e, balanced_i) == pytest.approx(0.0, abs=1e-9)


def test_raw_frame_measures_the_raw_piston_difference():
    from sil.plant.belt import drift_rate_mm_s, misalignment_mm

    params = _frame("raw")
    belt = params.belt
    p = to_vector(params)
    pos_e, pos_i = 31.0e-3, 29.0e-3
    assert misalignment_mm(p, pos_e, pos_i) == pytest.approx(2.0, abs=1e-9)
    omega = 20.0
    gain = 1.56 * 0.5 / 5.6
    assert drift_rate_mm_s(p, pos_e, pos_i, omega) == pytest.approx(
        gain * (2.0 - belt.structural_misalignment_mm) * omega, rel=1e-9)
    # force-balanced, the raw difference is the contacts' 3.9 mm short: the belt walks
    balanced_e, balanced_i = (belt.contact_ext_mm + 2.0) * 1e-3, (belt.contact_int_mm + 2.0) * 1e-3
    assert misalignment_mm(p, balanced_e, balanced_i) == pytest.approx(-3.9, abs=1e-9)
    assert drift_rate_mm_s(p, balanced_e, balanced_i, omega) == pytest.approx(gain * (-3.9 - 1.45) * omega, rel=1e-9)


def test_frames_share_one_zero_point_in_raw_millimetres():
    contact, raw = to_vector(_frame("contact")), to_vector(_frame("raw"))
    assert contact[P_DRIFT_ZERO_MM] == pytest.approx(1.45 + 29.5 - 33.4, abs=1e-12)
    assert raw[P_DRIFT_ZERO_MM] == pytest.approx(1.45, abs=1e-12)
    assert (contact[P_DRIFT_FRAME_MM], raw[P_DRIFT_FRAME_MM]) == (pytest.approx(29.5 - 33.4, abs=1e-12), 0.0)


def test_drift_per_turn_is_zero_at_the_structural_misalignment_in_either_frame():
    for frame in DRIFT_FRAMES:
        assert drift_per_turn_mm(1.45, 300.0, _frame(frame)) == pytest.approx(0.0, abs=1e-12)
        assert drift_per_turn_mm(2.45, 300.0, _frame(frame)) == pytest.approx(0.8754, abs=1e-3)


def test_drift_fitted_from_the_micrometer_in_the_raw_frame():
    # contacts 0.9 mm apart, so that every imposed raw difference keeps both edges taut; the contact
    # frame would put the zero 0.9 mm lower
    params = _frame("raw", structural_misalignment_mm=1.2, contact_ext_mm=31.5, contact_int_mm=32.4)
    slope, zero = fit_drift_line(drift_experiment(params, (-2.0, -1.0, 0.0, 1.0, 2.0), speed_rpm=200.0, seed=5))
    assert zero == pytest.approx(1.2, abs=0.15)
    assert slope == pytest.approx(0.878, rel=0.05)


def test_drift_frame_from_a_parameter_file_and_unknown_frames_refused():
    assert params_from_dict({"belt": {"drift_frame": "raw"}}, PlantParams()).belt.drift_frame == "raw"
    with pytest.raises(ConfigurationError, match="drift_frame must be one of 'contact', 'raw', not 'sideways'"):
        params_from_dict({"belt": {"drift_frame": "sideways"}}, PlantParams())
    with pytest.raises(ConfigurationError, match="drift_frame must be one of"):
        params_from_dict({"belt": {"drift_frame": 1.0}}, PlantParams())
    with pytest.raises(ConfigurationError, match="drift_frame"):
        to_vector(_frame("tilted"))
