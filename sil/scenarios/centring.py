"""Belt centring with the belt running (brief 5, item 8), and the spin-up.

centering-step: tension, spin the belt up, let the centring settle, then
step the lateral reference by 1 mm and watch 60 s. Requirements (brief
4): overshoot < 5 %, 5 % settling within 30 s and within 25 % of the
linear prediction of `ttb design`, steady error (mean of the last 10 s)
under 0.05 mm, all on the belt's true lateral position; the same figures
on the micrometer's reading (averaged over one belt revolution, which
removes its ripple) are reported beside them.
The step goes towards the internal side (13 -> 12 mm), as it did when
holding the belt straight took the external cylinder to about 66 kN and a
step the other way ran into its thrust budget; with both pistons sharing
dxi_ref either way fits (centering-step-up runs the other way at 150 km/h).
The settle time is long beside the loop's (it settles within about 5 s): the
scenario keeps the step after minutes at speed, as the bench would run it.
"""
from __future__ import annotations

from functools import partial

import numpy as np

from sil.metrics import step_metrics
from sil.plc import PlcLibrary
from sil.scenarios.base import Check, ScenarioResult
from sil.scenarios.bench import (BELT_CENTRE_MM, bench_rig, has_status, km_h_to_rpm, revolution_average,
                                 revolution_s, spin, tension)

MAX_SPEED_KM_H = 150.0  # brief 1
MIN_CENTRING_SPEED_KM_H = 10.0  # FB_CentringController: the lowest speed where centring runs
SPIN_UP_S_AT_MAX = 30.0  # 0 -> 150 km/h in 30 s; slower targets in proportion
SETTLE_S = 300.0
STEP_MM = -1.0
OBSERVE_S = 60.0
FINAL_WINDOW_S = 10.0
INITIAL_WINDOW_S = 2.0
OVERSHOOT_LIMIT_PCT = 5.0
SETTLING_LIMIT_S = 30.0
PREDICTION_TOLERANCE = 0.25  # settling within 25 % of the linear prediction
STEADY_ERROR_LIMIT_MM = 0.05
# `ttb design`'s linear prediction of the centring step (tools.design.analysis.predict_centring_step,
# discrete loop with the scan delay); tests/application checks these against the design.
PREDICTED_SETTLING_TIME_5PCT_S = 4.216
PREDICTED_OVERSHOOT_PCT = 0.116
SPIN_WINDOW_MM = 1.0  # the belt stays within +-1 mm of centre while spinning up
SPIN_OBSERVE_S = 20.0  # after reaching speed

PLOT_GROUPS = [
    ("belt lateral [mm]", ["belt_lateral_mm", "BeltLateral_mm"]),
    ("misalignment [mm]", ["DxiRef_mm", "misalignment_mm"]),
    ("belt reaction [N]", ["force_belt_ext_n", "force_belt_int_n"]),
    ("roller speed [rpm]", ["roller_speed_rpm"]),
]


def _run_to_speed(plc: PlcLibrary, speed_km_h: float, seed: int = 1):
    rig = bench_rig(plc, seed=seed)
    rig.run(0.5)
    tension(rig)
    rig.run(1.0)
    spin_start = rig.time_s
    spin(rig, km_h_to_rpm(speed_km_h), SPIN_UP_S_AT_MAX * speed_km_h / MAX_SPEED_KM_H)
    return rig, spin_start


def centering_step(plc: PlcLibrary, speed_km_h: float = MAX_SPEED_KM_H, step_mm: float = STEP_MM,
                   name: str = "centering-step") -> ScenarioResult:
    rig, _ = _run_to_speed(plc, speed_km_h)
    rig.run(SETTLE_S)
    t_step = rig.time_s
    target = BELT_CENTRE_MM + step_mm
    rig.set_input("HmiCentrePosition_mm", target)
    rig.run(OBSERVE_S)
    trace = rig.trace
    # the step is measured from where the belt was (the mean of the last seconds before it)
    before = (trace.t_s >= t_step - INITIAL_WINDOW_S) & (trace.t_s < t_step)
    true_initial = float(np.mean(trace["belt_lateral_mm"][before]))
    true = step_metrics(trace.t_s, trace["belt_lateral_mm"], t_step, true_initial, target, FINAL_WINDOW_S)
    averaged = revolution_average(trace["BeltLateral_mm"], revolution_s(speed_km_h), rig.period_s)
    measured_initial = float(np.mean(averaged[before]))
    measured = step_metrics(trace.t_s, averaged, t_step, measured_initial, target, FINAL_WINDOW_S)
    after = trace.window(t_step)
    budget_limited = bool(any(has_status(w, "BUDGET_LIMIT") for w in after["StatusWord"]))
    deviation = abs(true.settling_time_5pct_s - PREDICTED_SETTLING_TIME_5PCT_S) / PREDICTED_SETTLING_TIME_5PCT_S
    metrics = {
        "speed_km_h": speed_km_h,
        "step_mm": step_mm,
        "overshoot_pct": true.overshoot_pct,
        "settling_time_5pct_s": true.settling_time_5pct_s,
        "steady_state_error_mm": true.steady_state_error,
        "overshoot_measured_pct": measured.overshoot_pct,
        "settling_time_5pct_measured_s": measured.settling_time_5pct_s,
        "steady_state_error_measured_mm": measured.steady_state_error,
        "predicted_settling_time_5pct_s": PREDICTED_SETTLING_TIME_5PCT_S,
        "predicted_overshoot_pct": PREDICTED_OVERSHOOT_PCT,
        "settling_deviation_from_prediction": deviation,
        "budget_limited": budget_limited,
        "dxi_ref_mm": float(np.mean(after["DxiRef_mm"])),
        "force_ext_kN": float(np.mean(after["force_belt_ext_n"])) / 1e3,
        "force_int_kN": float(np.mean(after["force_belt_int_n"])) / 1e3,
        "step_at_s": t_step,
        "initial_mm": true_initial,
    }
    checks = [
        Check("overshoot_pct", true.overshoot_pct, OVERSHOOT_LIMIT_PCT, "<"),
        Check("settling_time_5pct_s", true.settling_time_5pct_s, SETTLING_LIMIT_S, "<="),
        Check("settling_deviation_from_prediction", deviation, PREDICTION_TOLERANCE, "<="),
        Check("steady_state_error_mm", true.steady_state_error, STEADY_ERROR_LIMIT_MM, "abs<"),
        Check("drive_enabled", float(np.min(after["DriveEnable"])), 0.5, ">"),
    ]
    return ScenarioResult(name, metrics, checks, trace, PLOT_GROUPS)


def spin_up(plc: PlcLibrary) -> ScenarioResult:
    """Tensioned, then 0 -> 150 km/h in 30 s: the belt stays within +-1 mm of centre."""
    rig, spin_start = _run_to_speed(plc, MAX_SPEED_KM_H)
    rig.run(SPIN_OBSERVE_S)
    trace = rig.trace.window(spin_start)
    excursion = float(np.max(np.abs(trace["belt_lateral_mm"] - BELT_CENTRE_MM)))
    started = trace.t_s[np.argmax(trace["CentringRunning"] > 0.5)] - spin_start
    metrics = {
        "max_excursion_mm": excursion,
        "max_excursion_measured_mm": float(np.max(np.abs(
            revolution_average(trace["BeltLateral_mm"], revolution_s(MIN_CENTRING_SPEED_KM_H), rig.period_s)
            - BELT_CENTRE_MM))),
        "centring_started_after_s": float(started),
        "final_speed_km_h": float(trace["belt_speed_km_h"][-1]),
        "peak_force_ext_kN": float(np.max(trace["force_belt_ext_n"])) / 1e3,
        "drive_enabled": bool(np.min(trace["DriveEnable"]) > 0.5),
    }
    checks = [
        Check("max_excursion_mm", excursion, SPIN_WINDOW_MM, "<"),
        Check("drive_enabled", float(metrics["drive_enabled"]), 0.5, ">"),
        Check("final_speed_km_h", metrics["final_speed_km_h"], MAX_SPEED_KM_H * 0.99, ">"),
    ]
    return ScenarioResult("spin-up", metrics, checks, rig.trace, PLOT_GROUPS)


centering_step_40 = partial(centering_step, speed_km_h=40.0, name="centering-step-40")
centering_step_lowest = partial(centering_step, speed_km_h=MIN_CENTRING_SPEED_KM_H, name="centering-step-lowest")
centering_step_up = partial(centering_step, step_mm=-STEP_MM, name="centering-step-up")
