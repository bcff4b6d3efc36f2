"""The campaign scenario: a whole short bench run, and the scenario names a sweep knows.

`tension-spin-centre`: from power-up, the tensioning of brief 4.2, the belt
spun up to 150 km/h, a tyre on it, the centring settled, then a 1 mm step of
the lateral reference; about 191 s of virtual time (centering-step takes
406 s), so a campaign of a hundred variations takes a minute or so. It is built from the pieces the
application's scenarios use (sil/scenarios/bench.py) and judged by their
requirements, on the plant's true signals:

    tension_done, force_ext/int_error_kN   40 kN +- 5 % each after TensionDone
    peak_force_kN                          under the over-force trip (69.5 kN)
    spin_excursion_mm                      the belt within +-1 mm of centre while spinning up
    final_speed_km_h                       150 km/h reached
    overshoot_pct, settling_time_5pct_s    the centring step: < 5 %, settled within 20 s
    steady_state_error_mm                  mean of the last 5 s within 0.05 mm
    drive_enabled, fault_word              the drive never stopped, no fault latched

The centring gets SETTLE_S = 120 s after the spin-up, not the
centering-step scenario's 300 s: the spin-up excites the loop's slow mode
(the controller's zero at 0.02 rad/s, time constant about 48 s), and the
step is measured from where the belt was just before it; after 60 s the
mode's remainder still shows as a 0.1 mm steady error on the default bench,
after 120 s (2.5 time constants) the step settles in about 11 s. The tyre load comes from the active
variation (sil/scenarios/variation.py), TYRE_LOAD_N by default, with a free-
rolling tyre at TYRE_SLIP_DEG: mostly a lateral force the belt's grip holds.
"""
from __future__ import annotations

import numpy as np

from sil.metrics import step_metrics
from sil.plc import PlcLibrary
from sil.scenarios import SCENARIOS, Check, Scenario, ScenarioResult, get_scenario
from sil.scenarios.bench import (BELT_CENTRE_MM, N_PER_KN, PRELOAD_KN, TENSIONING_TIMEOUT_S, bench_rig, km_h_to_rpm,
                                 spin, tension, window_mean)
from sil.scenarios.variation import current_variation

NAME = "tension-spin-centre"
START_AT_S = 0.5
HOLD_S = 1.0  # tension judged over this time after TensionDone
SPEED_KM_H = 150.0  # brief 1
SPIN_S = 30.0  # 0 -> 150 km/h as the spin-up scenario (the drive alone could in 13.3 s)
SETTLE_S = 120.0  # see the module docstring
STEP_MM = -1.0  # towards the internal side, as centering-step
OBSERVE_S = 25.0
FINAL_WINDOW_S = 5.0
BEFORE_STEP_S = 2.0  # the step starts from the mean of this time before it
TYRE_LOAD_N = 5000.0  # a moderate load (the bench takes up to 10 kN)
TYRE_SLIP_DEG = 2.0  # free-rolling tyre at a small drift angle
TYRE_MU_Y = 0.5  # lateral force coefficient at that angle
TYRE_MU_X = 0.015  # rolling resistance
FORCE_TOLERANCE_KN = 0.05 * PRELOAD_KN  # +-5 %, as the tensioning scenario
OVER_FORCE_TRIP_KN = 69.5  # ST_BenchParameters.OverForceTrip_N
SPIN_WINDOW_MM = 1.0  # as spin-up
OVERSHOOT_LIMIT_PCT = 5.0  # brief 4
SETTLING_LIMIT_S = 20.0  # brief 4: "about 20 s"
STEADY_ERROR_LIMIT_MM = 0.05

PLOT_GROUPS = [
    ("position [mm]", ["pos_ext_mm", "pos_int_mm"]),
    ("belt reaction [N]", ["force_belt_ext_n", "force_belt_int_n"]),
    ("belt lateral [mm]", ["belt_lateral_mm"]),
    ("belt speed [km/h]", ["belt_speed_km_h"]),
]


def tension_spin_centre(plc: PlcLibrary) -> ScenarioResult:
    variation = current_variation()
    tyre_load_n = TYRE_LOAD_N if variation.tyre_load_n is None else variation.tyre_load_n
    rig = bench_rig(plc)
    rig.run_until(START_AT_S)
    duration = tension(rig, TENSIONING_TIMEOUT_S)
    done_at = rig.time_s
    rig.run(HOLD_S)
    slip_deg = TYRE_SLIP_DEG if variation.tyre_slip_deg is None else variation.tyre_slip_deg
    for name, value in (("tyre_fz_n", tyre_load_n), ("tyre_slip_angle_deg", slip_deg),
                        ("tyre_mu_x", TYRE_MU_X), ("tyre_mu_y", TYRE_MU_Y)):
        rig.set_plant_input(name, value)
    rig.set_input("HmiTyreLoad_kN", max(tyre_load_n, 0.0) / N_PER_KN)
    spin_start = rig.time_s
    spin(rig, km_h_to_rpm(SPEED_KM_H), SPIN_S)
    rig.run(SETTLE_S)
    t_step = rig.time_s
    target = BELT_CENTRE_MM + STEP_MM
    rig.set_input("HmiCentrePosition_mm", target)
    rig.run(OBSERVE_S)
    trace = rig.trace
    before = trace.window(t_step - BEFORE_STEP_S, t_step)
    step = step_metrics(trace.t_s, trace["belt_lateral_mm"], t_step, float(np.mean(before["belt_lateral_mm"])),
                        target, FINAL_WINDOW_S)
    spinning = trace.window(spin_start, t_step)
    judged = (done_at, done_at + HOLD_S)
    force_ext = window_mean(trace, "force_belt_ext_n", *judged) / N_PER_KN
    force_int = window_mean(trace, "force_belt_int_n", *judged) / N_PER_KN
    running = trace.window(spin_start)
    metrics = {
        "tension_done": duration is not None,
        "tensioning_s": float("inf") if duration is None else duration,
        "force_ext_kN": force_ext,
        "force_int_kN": force_int,
        "peak_force_kN": float(max(np.max(trace["force_belt_ext_n"]), np.max(trace["force_belt_int_n"]))) / N_PER_KN,
        "spin_excursion_mm": float(np.max(np.abs(spinning["belt_lateral_mm"] - BELT_CENTRE_MM))),
        "final_speed_km_h": float(trace["belt_speed_km_h"][-1]),
        "overshoot_pct": step.overshoot_pct,
        "settling_time_5pct_s": step.settling_time_5pct_s,
        "steady_state_error_mm": step.steady_state_error,
        "tyre_load_n": tyre_load_n,
        "fault_word": int(np.max(trace["FaultWord"])),
    }
    checks = [
        Check("tension_done", float(metrics["tension_done"]), 0.5, ">"),
        Check("force_ext_error_kN", force_ext - PRELOAD_KN, FORCE_TOLERANCE_KN, "abs<"),
        Check("force_int_error_kN", force_int - PRELOAD_KN, FORCE_TOLERANCE_KN, "abs<"),
        Check("peak_force_kN", metrics["peak_force_kN"], OVER_FORCE_TRIP_KN, "<"),
        Check("spin_excursion_mm", metrics["spin_excursion_mm"], SPIN_WINDOW_MM, "<"),
        Check("final_speed_km_h", metrics["final_speed_km_h"], SPEED_KM_H * 0.99, ">"),
        Check("overshoot_pct", step.overshoot_pct, OVERSHOOT_LIMIT_PCT, "<"),
        Check("settling_time_5pct_s", step.settling_time_5pct_s, SETTLING_LIMIT_S, "<="),
        Check("steady_state_error_mm", step.steady_state_error, STEADY_ERROR_LIMIT_MM, "abs<"),
        Check("drive_enabled", float(np.min(running["DriveEnable"])), 0.5, ">"),
        Check("fault_word", float(metrics["fault_word"]), 0.0, "<="),
    ]
    return ScenarioResult(NAME, metrics, checks, trace, PLOT_GROUPS)


CAMPAIGN_SCENARIOS = {NAME: Scenario(NAME, "tension, spin to 150 km/h with a tyre, 1 mm centring step (~191 s)",
                                     tension_spin_centre)}


def resolve_scenario(name: str) -> Scenario:
    """A campaign scenario, a registered one, or a scenario file."""
    if name in CAMPAIGN_SCENARIOS and name not in SCENARIOS:
        return CAMPAIGN_SCENARIOS[name]
    return get_scenario(name)
