"""Operator sequences around the tensioning: stop and resume, release,
refused parameters and requests.

- START_STOP off during tensioning: the sequence stops and the pistons
  hold where they are; START_STOP on again resumes it to TensionDone.
- Release, only with the belt stopped: a request while the belt turns is
  refused (status bit) and the tension kept; with the belt stopped both
  pistons back off together until the belt is slack, then park.
- An inadmissible operator parameter is refused with its status bit and
  never used: a preload request of 55 kN (beyond the 40 kN of brief 2)
  leaves the 40 kN in force.
- Manual mode is refused while the belt is tensioned.
"""
from __future__ import annotations

import numpy as np

from sil.plc import PlcLibrary
from sil.scenarios.base import Check, ScenarioResult
from sil.scenarios.bench import (N_PER_KN, PRELOAD_KN, STATE_CODES, bench_rig, has_status, km_h_to_rpm,
                                 run_until_output, spin, tension, window_mean)

STOP_AFTER_S = 11.0  # START_STOP off this long after it went on: the approach has reached the belt
HOLD_S = 5.0
HOLD_SETTLE_S = 1.0  # the loops catch up with the stopped ramp
HOLD_DRIFT_MM = 0.02  # the pistons hold within two transducer counts of the frozen references
HOLD_FROZEN_MM = 1.0e-4
HOLD_FORCE_CHANGE_KN = 1.0
FORCE_TOLERANCE = 0.05
SLACK_KN = 1.0  # ST_BenchParameters.SlackForce_N
RELEASE_TIMEOUT_S = 30.0
RUN_SPEED_KM_H = 40.0
REQUEST_PULSE_S = 0.2
REFUSED_PRELOAD_KN = 55.0
PLOT_GROUPS = [
    ("position [mm]", ["pos_ext_mm", "pos_int_mm", "RefExt_mm", "RefInt_mm"]),
    ("belt reaction [N]", ["force_belt_ext_n", "force_belt_int_n"]),
    ("state", ["StateCode", "TensionDone"]),
]


def stop_during_tensioning(plc: PlcLibrary) -> ScenarioResult:
    rig = bench_rig(plc)
    rig.run(0.5)
    rig.set_input("HmiStartStop", True)
    rig.run(STOP_AFTER_S)
    t_stop = rig.time_s
    rig.set_input("HmiStartStop", False)
    rig.run(HOLD_S)
    held = rig.trace.window(t_stop + HOLD_SETTLE_S)
    # held where the sequence stopped: references frozen, pistons on them, forces steady
    frozen = max(float(np.ptp(held["RefExt_mm"])), float(np.ptp(held["RefInt_mm"])))
    # a type-2 loop overshoots a stopped ramp a little, then returns: judged at the end
    end = rig.trace.window(t_stop + HOLD_S - HOLD_SETTLE_S, t_stop + HOLD_S)
    drift = max(float(np.max(np.abs(end["pos_ext_mm"] - end["RefExt_mm"]))),
                float(np.max(np.abs(end["pos_int_mm"] - end["RefInt_mm"]))))
    force_change = max(float(np.ptp(held["force_belt_ext_n"])), float(np.ptp(held["force_belt_int_n"]))) / N_PER_KN
    state_held = float(np.all(held["StateCode"] == STATE_CODES["HOLD"]))
    done_while_held = float(np.max(held["TensionDone"]))
    duration = tension(rig)
    trace = rig.trace
    t_done = rig.time_s
    rig.run(1.0)
    force_ext = window_mean(rig.trace, "force_belt_ext_n", t_done) / N_PER_KN
    force_int = window_mean(rig.trace, "force_belt_int_n", t_done) / N_PER_KN
    tolerance = FORCE_TOLERANCE * PRELOAD_KN
    checks = [
        Check("state_hold", state_held, 0.5, ">"),
        Check("reference_change_mm", frozen, HOLD_FROZEN_MM, "<"),
        Check("hold_error_mm", drift, HOLD_DRIFT_MM, "<="),
        Check("force_change_kN", force_change, HOLD_FORCE_CHANGE_KN, "<"),
        Check("not_done_while_held", done_while_held, 0.5, "<"),
        Check("resumed_to_done", float(duration is not None), 0.5, ">"),
        Check("force_ext_error_kN", force_ext - PRELOAD_KN, tolerance, "abs<"),
        Check("force_int_error_kN", force_int - PRELOAD_KN, tolerance, "abs<"),
    ]
    metrics = {"stopped_at_s": t_stop, "hold_error_mm": drift, "hold_force_change_kN": force_change, "force_at_stop_ext_kN":
               float(np.mean(held["force_belt_ext_n"])) / N_PER_KN, "force_at_stop_int_kN":
               float(np.mean(held["force_belt_int_n"])) / N_PER_KN, "force_ext_kN": force_ext,
               "force_int_kN": force_int, "resume_duration_s": float("inf") if duration is None else duration}
    return ScenarioResult("stop-during-tensioning", metrics, checks, rig.trace, PLOT_GROUPS)


def release(plc: PlcLibrary) -> ScenarioResult:
    rig = bench_rig(plc)
    rig.run(0.5)
    tension(rig)
    rig.run(1.0)
    spin(rig, km_h_to_rpm(RUN_SPEED_KM_H), 8.0)
    rig.run(2.0)
    # a request with the belt turning: refused, tension kept
    t_refused = rig.time_s
    rig.set_input("HmiRelease", True)
    rig.run(REQUEST_PULSE_S)
    refused = has_status(rig.output("StatusWord"), "RELEASE_REFUSED")
    rig.set_input("HmiRelease", False)
    rig.run(1.0)
    # the refused request must leave each side's reaction where the centring holds it (the split of
    # dxi_ref puts the two sides apart by K dxi_ref / 6 while the belt turns: docs/application.md)
    before = rig.trace.window(t_refused - 1.0, t_refused)
    kept = rig.trace.window(t_refused)
    kept_force = float(max(np.max(np.abs(kept[name] - np.mean(before[name])))
                           for name in ("force_belt_ext_n", "force_belt_int_n"))) / N_PER_KN
    # stop the belt, then release
    rig.set_plant_input("roller_speed_ref_rpm", 0.0)
    run_until_output(rig, "RollerSpeed_rpm", lambda v: abs(v) < 1.0, RELEASE_TIMEOUT_S)
    rig.run(1.0)
    t_release = rig.time_s
    rig.set_input("HmiRelease", True)
    rig.run(REQUEST_PULSE_S)
    rig.set_input("HmiRelease", False)
    finished = run_until_output(rig, "StateCode", lambda v: v == STATE_CODES["READY"], RELEASE_TIMEOUT_S)
    rig.run(1.0)
    after = rig.trace.window(t_release)
    checks = [
        Check("refused_while_turning", float(refused), 0.5, ">"),
        Check("tension_change_while_turning_kN", kept_force, PRELOAD_KN * FORCE_TOLERANCE, "<"),
        Check("released", float(finished is not None), 0.5, ">"),
        Check("slack_force_kN", max(rig.plant_value("force_belt_ext_n"), rig.plant_value("force_belt_int_n"))
              / N_PER_KN, SLACK_KN, "<"),
        Check("tension_done_cleared", rig.output("TensionDone"), 0.5, "<"),
        Check("drive_disabled", float(np.max(after["DriveEnable"])), 0.5, "<"),
    ]
    metrics = {"release_duration_s": float("inf") if finished is None else finished - t_release,
               "parked_ext_mm": rig.plant_value("pos_ext_mm"), "parked_int_mm": rig.plant_value("pos_int_mm"),
               "max_force_change_while_refused_kN": kept_force}
    return ScenarioResult("release", metrics, checks, rig.trace, PLOT_GROUPS)


def refused_parameter(plc: PlcLibrary) -> ScenarioResult:
    rig = bench_rig(plc)
    rig.set_input("HmiPreloadForce_kN", REFUSED_PRELOAD_KN)
    rig.run(0.5)
    refused = has_status(rig.output("StatusWord"), "PRELOAD_FORCE")
    duration = tension(rig)
    t_done = rig.time_s
    rig.set_input("HmiManualMode", True)
    rig.run(1.0)
    manual_refused = has_status(rig.output("StatusWord"), "MANUAL_REFUSED")
    in_manual = rig.output("StateCode") == STATE_CODES["MANUAL"]
    force_ext = window_mean(rig.trace, "force_belt_ext_n", t_done) / N_PER_KN
    force_int = window_mean(rig.trace, "force_belt_int_n", t_done) / N_PER_KN
    tolerance = FORCE_TOLERANCE * PRELOAD_KN
    checks = [
        Check("preload_refused", float(refused), 0.5, ">"),
        Check("tension_done", float(duration is not None), 0.5, ">"),
        Check("force_ext_error_kN", force_ext - PRELOAD_KN, tolerance, "abs<"),
        Check("force_int_error_kN", force_int - PRELOAD_KN, tolerance, "abs<"),
        Check("manual_refused", float(manual_refused), 0.5, ">"),
        Check("not_in_manual", float(in_manual), 0.5, "<"),
    ]
    metrics = {"requested_preload_kN": REFUSED_PRELOAD_KN, "force_ext_kN": force_ext, "force_int_kN": force_int,
               "status_word": int(rig.output("StatusWord"))}
    return ScenarioResult("refused-parameter", metrics, checks, rig.trace, PLOT_GROUPS)
