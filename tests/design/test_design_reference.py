"""The reference control laws: frequency response against the brief's controllers,
float32 arithmetic, limits, anti-windup and the speed schedule."""
from __future__ import annotations

import math

import numpy as np
import pytest

from tools.design import reference
from tools.design.reference import CentringControllerReference, PositionControllerReference, measure_frequency_response
from tools.design.requirements import CENTRING_REQUIREMENTS, POSITION_REQUIREMENTS

T = 1.0e-3
UNLIMITED = 1.0e30


def _band(req, points: int) -> np.ndarray:
    return np.logspace(math.log10(req.band_low_hz), math.log10(req.band_high_hz), points)


def _assert_matches_continuous(measured, continuous, req) -> None:
    ratio = measured.response / continuous(1j * measured.omega_rad_s)
    gain_db = 20.0 * np.log10(np.abs(ratio))
    phase_deg = np.degrees(np.angle(ratio))
    for f, g, p in zip(measured.frequency_hz, gain_db, phase_deg):
        assert abs(g) < req.match_gain_db, f"{f:.4g} Hz: gain off by {g:.3f} dB"
        assert abs(p) < req.match_phase_deg, f"{f:.4g} Hz: phase off by {p:.3f} deg"


def test_position_reference_matches_gc_xi_from_0_1_to_50_hz() -> None:
    ref = PositionControllerReference(command_limit_pct=UNLIMITED)
    measured = measure_frequency_response(
        ref.run, _band(POSITION_REQUIREMENTS, 9), T, settle_s=0.1, amplitude=0.1, reset=ref.reset
    )
    _assert_matches_continuous(measured, ref.design.continuous, POSITION_REQUIREMENTS)


def test_centring_reference_matches_gc_eta_from_0_001_to_1_hz() -> None:
    ref = CentringControllerReference(output_limit_mm=UNLIMITED)
    measured = measure_frequency_response(
        ref.run_scheduled, _band(CENTRING_REQUIREMENTS, 7), T, settle_s=40.0, amplitude=1e-4, reset=ref.reset
    )
    _assert_matches_continuous(measured, ref.design.continuous, CENTRING_REQUIREMENTS)


def test_measured_response_is_the_realization_response() -> None:
    """The simulated recursion and the analysis' closed-form response are the same system."""
    ref = PositionControllerReference(command_limit_pct=UNLIMITED)
    measured = measure_frequency_response(ref.run, np.array([0.3, 3.0, 30.0]), T, 0.1, 0.1, reset=ref.reset)
    exact = ref.design.frequency_response(measured.omega_rad_s)
    assert measured.response == pytest.approx(exact, rel=1e-4)


def test_position_kernel_rounds_every_operation_to_float32() -> None:
    """The compiled kernel gives bit for bit what numpy float32 scalar arithmetic gives."""
    ref = PositionControllerReference()
    errors = np.random.default_rng(7).normal(0.0, 2.0, 3000).astype(np.float32)
    compiled = ref.run(errors)
    state = np.zeros(3, dtype=np.float32)
    plain = np.empty_like(errors)
    reference._position_kernel(ref.coefficients, ref.limit, state, errors, plain, np.zeros(errors.shape, bool))
    assert compiled.dtype == np.float32
    assert np.array_equal(compiled, plain)
    assert np.array_equal(ref.state, state)


def test_position_command_is_limited_and_the_integrator_does_not_wind_up() -> None:
    ref = PositionControllerReference()
    saturating = ref.run(np.full(2000, 10.0))  # 10 mm error held for 2 s
    assert np.max(np.abs(saturating)) == pytest.approx(30.0)
    assert ref.saturated
    # Unclamped, the integrator would hold A * 10 mm * 2 s = 429 %; clamped it stays near the limit.
    assert ref.integral_pct < 30.0
    # Error gone: the lag part decays in a few ms and the command leaves the limit at once
    # (a wound-up integrator would hold it at +30 % for seconds).
    recovered = ref.run(np.zeros(50))
    assert abs(recovered[-1]) < 30.0 and not ref.saturated


def test_position_step_from_reference_and_position_is_their_float32_difference() -> None:
    ref = PositionControllerReference()
    u = ref.step(31.25, 31.0)
    d = ref.design
    expected = np.float32(d.integrator_gain) * np.float32(0.25) + np.float32(d.gains[0]) * np.float32(0.25)
    assert u == pytest.approx(float(expected), rel=1e-6)


def test_centring_output_is_limited_to_4_mm_and_recovers_at_once() -> None:
    ref = CentringControllerReference()
    out = ref.run(np.full(200_000, 5.0), 100.0)  # 5 mm error at 100 rpm for 200 s
    assert np.max(out) == pytest.approx(4.0)
    # Unclamped, the integrator would hold 1.4 rpm/s * 0.05 mm/rpm * 200 s = 14 mm.
    assert ref.integral_mm < 4.0
    back = ref.run(np.zeros(2000), 100.0)  # error gone: out of the limit within 2 s
    assert abs(back[-1]) < 4.0 and not ref.saturated


def test_centring_schedule_acts_ahead_of_the_states_so_a_speed_change_does_not_jump() -> None:
    """With the 1/n applied after the states, halving n would double dxi_ref at once."""
    ref = CentringControllerReference(output_limit_mm=UNLIMITED)
    before = ref.run(np.full(20_000, 0.2), 800.0)
    after = ref.run(np.full(2, 0.2), 400.0)
    jump = after[0] - before[-1]
    assert abs(jump) < 0.01 * abs(before[-1]), f"dxi_ref jumped by {jump:.4g} mm at the speed change"


def test_centring_refuses_a_zero_speed_and_keeps_the_sign_of_a_reverse_one() -> None:
    with pytest.raises(ValueError, match="non-zero"):
        CentringControllerReference().run(np.zeros(3), 0.0)
    forward = CentringControllerReference().run(np.full(100, 0.5), 300.0)
    reverse = CentringControllerReference().run(np.full(100, 0.5), -300.0)
    assert np.array_equal(reverse, -forward)


class _Float32Centring(CentringControllerReference):
    dtype = np.float32


def test_a_real_precision_centring_integrator_would_stop_integrating_small_errors() -> None:
    """Why the centring DUT is LREAL: holding about 1.5 mm (the structural misalignment),
    a 0.0005 mm error at 150 km/h must still move the integrator (3e-8 mm per scan, a
    quarter of a float32 step there)."""
    speed_rpm = 795.8
    moved = {}
    for cls in (CentringControllerReference, _Float32Centring):
        ref = cls(output_limit_mm=UNLIMITED)
        ref.state[0] = 1.5
        ref.run(np.full(10_000, 0.0005), speed_rpm)
        moved[cls.dtype] = ref.integral_mm - 1.5
    expected = 2 * ref.design.integrator_gain * 0.0005 / speed_rpm * 10_000
    assert moved[np.float64] == pytest.approx(expected, rel=1e-3)
    assert abs(moved[np.float32]) < 0.1 * expected
