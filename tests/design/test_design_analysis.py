"""Loop figures: cross-checked against python-control and against a scan-by-scan
simulation of the reference controllers with the sampled plant."""
from __future__ import annotations

import math

import control as ct
import numpy as np
import pytest

from tools.design.analysis import (
    centring_loop,
    controller_match,
    frequency_response,
    position_loop,
    predict_centring_step,
    predict_position_step,
)
from tools.design.reference import CentringControllerReference, CentringReferenceFilter, PositionControllerReference

LOOPS = {"position": position_loop, "centering": centring_loop}


@pytest.mark.parametrize("key", LOOPS)
@pytest.mark.parametrize("discrete", [False, True], ids=["continuous", "discrete"])
def test_batched_frequency_response_is_python_controls(key, discrete) -> None:
    loop = LOOPS[key]()
    system = loop.loop_system(discrete)
    w = np.logspace(-2, 3, 25)
    x = np.exp(1j * w * loop.period_s) if discrete else 1j * w
    assert frequency_response(system, w) == pytest.approx(np.asarray(system(x)).ravel(), rel=1e-9)


@pytest.mark.parametrize("key", LOOPS)
def test_continuous_margins_agree_with_python_control(design, key) -> None:
    lr = getattr(design, key)
    gm, pm, _, wpc, wgc, _ = ct.stability_margins(lr.loop.continuous_loop_tf())
    m = lr.continuous
    assert m.crossover_rad_s == pytest.approx(wgc, rel=1e-6)
    assert m.phase_margin_deg == pytest.approx(pm, abs=1e-4)
    assert m.gain_margin_db == pytest.approx(20 * math.log10(gm), abs=1e-4)
    assert m.phase_crossover_rad_s == pytest.approx(wpc, rel=1e-6)


@pytest.mark.parametrize("key", LOOPS)
def test_discrete_loop_loses_the_phase_of_one_and_a_half_samples_at_crossover(design, key) -> None:
    """ZOH (T/2) and the computation delay (T): 1.5 T of delay; Tustin adds no phase."""
    lr = getattr(design, key)
    c, d = lr.continuous, lr.discrete
    expected_loss = math.degrees(c.crossover_rad_s * 1.5 * lr.loop.period_s)
    assert d.crossover_rad_s == pytest.approx(c.crossover_rad_s, rel=1e-3)
    assert c.phase_margin_deg - d.phase_margin_deg == pytest.approx(expected_loss, abs=0.05)


@pytest.mark.parametrize("key", LOOPS)
def test_both_loops_meet_their_overshoot_requirement_and_are_stable(design, key) -> None:
    lr = getattr(design, key)
    for m in (lr.continuous, lr.discrete):
        assert m.stable
        assert m.overshoot_pct < lr.loop.requirements.overshoot_max_pct
        assert m.phase_margin_deg > 45.0 and m.gain_margin_db > 6.0


def test_continuous_step_metrics_agree_with_python_control_step_info(design) -> None:
    """step_info on a long run (final value close to 1) gives the same overshoot and settling time."""
    lr = design.position
    closed = ct.feedback(lr.loop.continuous_loop_tf(), 1)
    t = np.linspace(0.0, 10.0, 100_001)
    response = ct.step_response(closed, t)
    info = ct.step_info(response.outputs, t, SettlingTimeThreshold=0.05)
    assert lr.continuous.overshoot_pct == pytest.approx(info["Overshoot"], abs=0.05)
    assert lr.continuous.settling_time_5pct_s == pytest.approx(info["SettlingTime"], abs=2e-4)


def _closed_loop_with_reference(loop, controller_step, reference: float, scans: int) -> np.ndarray:
    """Scan by scan: read y, compute u from the error, apply u to the plant from the next scan on."""
    plant = loop.discrete_plant()
    a, b, c = (np.asarray(m, dtype=float) for m in (plant.A, plant.B, plant.C))
    x = np.zeros(a.shape[0])
    applied = 0.0
    outputs = np.empty(scans)
    for k in range(scans):
        y = float((c @ x)[0])
        outputs[k] = y
        u = controller_step(reference - y)
        x = a @ x + b[:, 0] * applied
        applied = u
    return outputs


def _metrics(outputs: np.ndarray, reference: float, period_s: float) -> tuple[float, float]:
    y = outputs / reference
    outside = np.nonzero(np.abs(y - 1.0) > 0.05)[0]
    return (float(np.max(y)) - 1.0) * 100.0, (outside[-1] + 1) * period_s


def test_position_step_prediction_matches_the_float32_controller_in_the_loop() -> None:
    loop = position_loop()
    prediction = predict_position_step()
    ref = PositionControllerReference()
    step_mm = 0.5  # inside the linear range (largest linear step about 1.1 mm)
    out = _closed_loop_with_reference(loop, lambda e: ref.step(e, 0.0), step_mm, 400)
    overshoot, settling = _metrics(out, step_mm, loop.period_s)
    assert not ref.saturated
    assert overshoot == pytest.approx(prediction.overshoot_pct, abs=0.01)
    assert settling == pytest.approx(prediction.settling_time_5pct_s, abs=1.5e-3)


def test_centring_step_prediction_matches_the_lreal_controller_in_the_loop() -> None:
    loop = centring_loop()
    prediction = predict_centring_step()
    ref = CentringControllerReference()
    speed_rpm = 500.0  # n cancels: any speed gives the same normalised step
    step_mm = 2.0
    gp_times_n = loop.plant.scaled(speed_rpm, "Gp")
    physical = type(loop)(loop.requirements, gp_times_n, loop.design)
    reference = CentringReferenceFilter(initial_mm=0.0)  # the FB filters the reference: e_f = F r - y

    def controller(error: float) -> float:
        return ref.step(error - (step_mm - reference.step(step_mm)), speed_rpm)

    out = _closed_loop_with_reference(physical, controller, step_mm, 30_000)
    overshoot, settling = _metrics(out, step_mm, loop.period_s)
    assert overshoot == pytest.approx(prediction.overshoot_pct, abs=0.01)
    assert settling == pytest.approx(prediction.settling_time_5pct_s, abs=1.5e-3)


def test_step_predictions_are_the_design_figures(design) -> None:
    p = predict_centring_step()
    assert p.overshoot_pct == pytest.approx(design.centering.discrete.overshoot_pct, rel=1e-9)
    assert p.settling_time_5pct_s == pytest.approx(design.centering.discrete.settling_time_5pct_s, rel=1e-9)
    assert p.response[-1] == pytest.approx(1.0, abs=0.01)
    c = predict_centring_step(discrete=False)
    assert c.overshoot_pct == pytest.approx(design.centering.continuous.overshoot_pct, rel=1e-9)


@pytest.mark.parametrize("key", LOOPS)
def test_discrete_controllers_match_the_briefs_within_half_a_db_and_5_deg(key) -> None:
    loop = LOOPS[key]()
    match = controller_match(loop.design, loop.requirements)
    assert match.max_gain_error_db < loop.requirements.match_gain_db
    assert match.max_phase_error_deg < loop.requirements.match_phase_deg


def test_ripple_at_top_speed_is_not_amplified_and_the_belt_does_not_follow_it(design) -> None:
    r = design.ripple.summary()
    assert r["ripple_frequency_at_max_speed_hz"] == pytest.approx(7.44, abs=0.01)
    assert r["ripple_sensitivity_at_max_speed_db"] < 0.1
    assert r["ripple_complementary_sensitivity_at_max_speed_db"] < -20.0


def test_ripple_sensitivity_follows_the_loop_at_the_ripple_frequency(design) -> None:
    """|S| at the ripple frequency of a speed equals the loop's |S| there (n cancels)."""
    r = design.ripple
    loop = design.centering.loop
    i = len(r.speed_km_h) // 3
    w = 2 * math.pi * r.frequency_hz[i]
    value = loop.evaluate(loop.discrete_loop(), np.array([w]))[0]
    assert r.sensitivity_db[i] == pytest.approx(-20 * math.log10(abs(1 + value)), abs=1e-9)
    assert r.frequency_hz[i] == pytest.approx(r.speed_km_h[i] / 3.6 / 5.6, rel=1e-12)
