"""The demo mission: a whole bench run, operator's view, with its requirement table.

    ttb run mission --report report/

enable -> tension (brief 4.2) -> spin up to 150 km/h -> a tyre load on the
belt (10 kN, 2 deg of slip angle) -> two centring steps of the lateral
reference (13 -> 12 -> 13 mm) -> tyre off, stop -> release. Every phase
prints a progress line on stderr; each has its requirement checks (brief
sections 2 and 4, the application's): the result's table lists them with
measured value, limit and pass/fail, the metrics carry the phase times
and figures, the report's plots show the run.

The simulated run is about 290 s (wall: a few seconds, plus the first run's
compilation). The PLC starts with nothing learned: the drive is held at the
learning speed until the zero-drift misalignment is learned (docs/application.md),
so the first spin-up is judged against +-1.5 mm and must reach 150 km/h within
90 s of the request. Two minutes at speed (SETTLE_S) and the tyre's 12 s come
before the steps, which are judged against the requirements (overshoot < 5 %,
5 % settling within 30 s, steady error under 0.05 mm). A bench whose zero drift
lies out of reach (the application refuses to go faster, StatusWord bit 15) is
judged by what a refusal must do: no fault, the belt stopped near the learning
speed; the tyre and the steps are skipped, the release is not.
The returned trace is decimated to 10 ms (the report's CSV and plots);
the checks are computed on the full 1 ms trace.
"""
from __future__ import annotations

import sys
from typing import Callable

import numpy as np

from sil.metrics import step_metrics
from sil.plc import PlcLibrary
from sil.rig import Rig
from sil.scenarios.base import Check, Scenario, ScenarioResult
from sil.scenarios.bench import (BELT_CENTRE_MM, LEARN_SPEED_MARGIN_KM_H, LEARNING_LIMIT_S, N_PER_KN, PRELOAD_KN,
                                 SPEED_TIMEOUT_S, STATE_CODES, STRESS_LIMIT_MPA, TOTAL_REACTION_MIN_KN, bench_rig,
                                 km_h_to_rpm, run_until_output, spin, status_seen, status_time_s, tension, turning)
from sil.scenarios.protocol import BELT_SLACK, Setting, stated
from sil.trace import Trace

SPEED_KM_H = 150.0  # brief 1
SPIN_UP_S = 30.0
SETTLE_S = 120.0  # two minutes at speed before the tyre
TYRE_FZ_N = 10000.0  # brief 1: up to 10 kN on this bench
TYRE_SLIP_DEG = 2.0
TYRE_MU_X, TYRE_MU_Y = 0.015, 0.3  # rolling resistance; lateral force 3 kN at 2 deg (assumed tyre)
TYRE_RAMP_S = 2.0
TYRE_SETTLE_S = 10.0
STEPS_MM = (-1.0, 1.0)  # 13 -> 12 -> 13 mm
STEP_OBSERVE_S = 40.0
STEP_FINAL_WINDOW_S = 10.0
STEP_INITIAL_WINDOW_S = 2.0
STOP_TIMEOUT_S = 30.0
RELEASE_TIMEOUT_S = 30.0
REQUEST_PULSE_S = 0.2
# requirements
FORCE_TOLERANCE = 0.05  # tension: 40 kN +- 5 % each (brief 4.2)
SPIN_WINDOW_MM = 1.5  # the first spin-up with nothing learned stays within +-1.5 mm of centre
OVERSHOOT_LIMIT_PCT = 5.0  # brief 4, centring
SETTLING_LIMIT_S = 30.0  # brief 4: about 20 s, slow on purpose; the application's 30 s
STEADY_ERROR_LIMIT_MM = 0.05
SLACK_KN = 1.0  # ST_BenchParameters.SlackForce_N
SPEED_REACHED = 0.99
DECIMATION = 10  # the returned trace: one row per 10 scans

PLOT_GROUPS = [
    ("actuator position and reference [mm]", ["pos_ext_mm", "pos_int_mm", "RefExt_mm", "RefInt_mm"]),
    ("thrust p_up S_up - p_dw S_dw and belt reaction [N]",
     ["thrust_ext_n", "thrust_int_n", "force_belt_ext_n", "force_belt_int_n"]),
    ("chamber pressure [bar]", ["p_up_ext_bar", "p_dw_ext_bar", "p_up_int_bar", "p_dw_int_bar"]),
    ("belt lateral position: micrometer as the PLC reads it, and true [mm]", ["BeltLateral_mm", "belt_lateral_mm"]),
    ("valve command [%]", ["u.valve_ext_pct", "u.valve_int_pct"]),
    ("roller speed [rpm]", ["roller_speed_rpm"]),
    ("supervisor state (0 disabled .. 5 tensioned, 6 releasing, 7 fault)", ["StateCode", "DriveEnable"]),
]


def stderr_progress(line: str) -> None:
    print(f"mission: {line}", file=sys.stderr, flush=True)


def mission(plc: PlcLibrary, seed: int = 1, progress: Callable[[str], None] = stderr_progress) -> ScenarioResult:
    rig = bench_rig(plc, seed=seed, enable=False)
    events: dict[str, float] = {}

    def phase(name: str, text: str) -> None:
        events[name] = rig.time_s
        progress(f"{text} (t = {rig.time_s:.1f} s)")

    rig.run(0.5)
    phase("enable", "ENABLE")
    rig.set_input("HmiEnable", True)
    rig.run(0.5)
    phase("tension", "tensioning (brief 4.2)")
    tension_s = tension(rig)
    rig.run(1.0)
    phase("spin_up", f"spin-up to {SPEED_KM_H:g} km/h")
    spin(rig, km_h_to_rpm(SPEED_KM_H), SPIN_UP_S)
    reached = run_until_output(rig, "RollerSpeed_rpm", lambda v: v >= SPEED_REACHED * km_h_to_rpm(SPEED_KM_H),
                               events["spin_up"] + SPEED_TIMEOUT_S - rig.time_s)
    events["at_speed"] = rig.time_s
    refused = status_seen(rig.trace.window(events["spin_up"]), "OUT_OF_REACH")
    steps = []
    if refused:
        progress("the belt cannot be held straight: the application refused to go faster")
        events["tyre_on"] = rig.time_s
    else:
        rig.run(SETTLE_S)
        phase("tyre_on", f"tyre load {TYRE_FZ_N / N_PER_KN:g} kN at {TYRE_SLIP_DEG:g} deg")
        _tyre(rig, TYRE_FZ_N)
        rig.run(TYRE_SETTLE_S)
        reference = BELT_CENTRE_MM
        for number, step_mm in enumerate(STEPS_MM, start=1):
            phase(f"step_{number}", f"centring step {reference:g} -> {reference + step_mm:g} mm")
            steps.append((rig.time_s, reference, reference + step_mm))
            reference += step_mm
            rig.set_input("HmiCentrePosition_mm", reference)
            rig.run(STEP_OBSERVE_S)
    phase("stop", "tyre off, stop")
    _tyre(rig, 0.0)
    rig.set_plant_input("roller_speed_ref_rpm", 0.0)
    stopped = run_until_output(rig, "RollerSpeed_rpm", lambda v: abs(v) < 1.0, STOP_TIMEOUT_S)
    rig.run(1.0)
    phase("release", "release")
    rig.set_input("HmiRelease", True)
    rig.run(REQUEST_PULSE_S)
    rig.set_input("HmiRelease", False)
    released = run_until_output(rig, "StateCode", lambda v: v == STATE_CODES["READY"], RELEASE_TIMEOUT_S)
    rig.run(1.0)
    events["end"] = rig.time_s
    trace = rig.trace
    metrics, checks = _judge(trace, events, steps, tension_s, stopped, released, reached, refused)
    result = ScenarioResult("mission", metrics, checks, _decimated(trace), PLOT_GROUPS)
    setting = Setting("demo mission", f"{BELT_SLACK} -> tensioned, {PRELOAD_KN:g} kN per actuator -> slack",
                      "both pistons at their retracted stops (power-up), PLC disabled", seed)
    result = stated(result, setting, 0.0, trace=trace)
    progress(f"done (t = {rig.time_s:.1f} s): {sum(c.passed for c in result.checks)} of {len(result.checks)} "
             "checks passed")
    return result


def _tyre(rig: Rig, fz_n: float) -> None:
    """Ramp the tyre's vertical load to fz_n over TYRE_RAMP_S (slip angle and coefficients set)."""
    rig.set_plant_input("tyre_slip_angle_deg", TYRE_SLIP_DEG)
    rig.set_plant_input("tyre_mu_x", TYRE_MU_X)
    rig.set_plant_input("tyre_mu_y", TYRE_MU_Y)
    start = rig.u[rig.plant.input_index("tyre_fz_n")]
    steps = 20
    for k in range(1, steps + 1):
        rig.set_plant_input("tyre_fz_n", start + (fz_n - start) * k / steps)
        rig.run(TYRE_RAMP_S / steps)


def _judge(trace: Trace, events: dict[str, float], steps: list[tuple[float, float, float]],
           tension_s: float | None, stopped: float | None, released: float | None, reached: float | None,
           refused: bool) -> tuple[dict, list[Check]]:
    metrics: dict = {f"event_{name}_s": t for name, t in events.items()}
    checks: list[Check] = []
    # tension (brief 4.2)
    tensioned = trace.window(events["spin_up"] - 0.5, events["spin_up"])
    force_ext = float(np.mean(tensioned["force_belt_ext_n"])) / N_PER_KN
    force_int = float(np.mean(tensioned["force_belt_int_n"])) / N_PER_KN
    metrics |= {"tension_duration_s": float("inf") if tension_s is None else tension_s,
                "tension_force_ext_kN": force_ext, "tension_force_int_kN": force_int}
    checks += [Check("tension_done", float(tension_s is not None), 0.5, ">"),
               Check("tension_force_ext_error_kN", force_ext - PRELOAD_KN, FORCE_TOLERANCE * PRELOAD_KN, "abs<"),
               Check("tension_force_int_error_kN", force_int - PRELOAD_KN, FORCE_TOLERANCE * PRELOAD_KN, "abs<")]
    # the whole run while the belt turns: stress, edges, total tension, faults
    turned = turning(trace)
    metrics |= {"refused": refused, "fault_word": int(np.bitwise_or.reduce(trace["FaultWord"].astype(np.int64))),
                "peak_stress_MPa": float(np.max(trace["belt_stress_mpa"])),
                "min_edge_stretch_mm": float(np.min(turned["belt_edge_stretch_min_mm"])) if len(turned) else 0.0,
                "min_total_reaction_kN": float(np.min(turned["force_belt_ext_n"] + turned["force_belt_int_n"]))
                / N_PER_KN if len(turned) else 0.0}
    checks += [Check("fault_word", float(metrics["fault_word"]), 0.0, "<="),
               Check("peak_stress_MPa", metrics["peak_stress_MPa"], STRESS_LIMIT_MPA, "<"),
               Check("min_edge_stretch_mm", metrics["min_edge_stretch_mm"], 0.0, ">"),
               Check("min_total_reaction_kN", metrics["min_total_reaction_kN"], TOTAL_REACTION_MIN_KN, ">")]
    if refused:
        after = trace.window(events["spin_up"])
        metrics |= {"max_speed_km_h": float(np.max(after["belt_speed_km_h"])),
                    "max_lateral_excursion_mm": float(np.max(np.abs(after["belt_lateral_mm"] - BELT_CENTRE_MM)))}
        checks += [Check("max_speed_km_h", metrics["max_speed_km_h"], LEARN_SPEED_MARGIN_KM_H, "<"),
                   Check("max_lateral_excursion_mm", metrics["max_lateral_excursion_mm"], 4.0, "<")]
        return metrics, checks + _end_checks(trace, events, stopped, released, metrics)
    # spin-up
    spinning = trace.window(events["spin_up"], events["tyre_on"])
    excursion = float(np.max(np.abs(spinning["belt_lateral_mm"] - BELT_CENTRE_MM)))
    speed = float(np.mean(trace.window(events["tyre_on"] - 1.0, events["tyre_on"])["belt_speed_km_h"]))
    learning_s = status_time_s(spinning, "LEARNING", where=spinning["DriveEnable"] > 0.5)
    metrics |= {"spin_up_max_excursion_mm": excursion, "speed_km_h": speed, "learning_s": learning_s,
                "time_to_speed_s": float("inf") if reached is None else reached - events["spin_up"]}
    checks += [Check("spin_up_max_excursion_mm", excursion, SPIN_WINDOW_MM, "<"),
               Check("time_to_speed_s", metrics["time_to_speed_s"], SPEED_TIMEOUT_S, "<="),
               Check("learning_s", learning_s, LEARNING_LIMIT_S, "<="),
               Check("speed_km_h", speed, SPEED_REACHED * SPEED_KM_H, ">")]
    # tyre load
    loaded = trace.window(events["tyre_on"], events["stop"])
    metrics |= {"tyre_force_long_n": float(np.mean(loaded["tyre_force_long_n"])),
                "tyre_force_lat_n": float(np.mean(loaded["tyre_force_lat_n"])),
                "max_lateral_slip_mm_s": float(np.max(np.abs(loaded["lateral_slip_mm_s"]))),
                "max_longitudinal_grip_ratio": float(np.max(loaded["longitudinal_grip_ratio"]))}
    checks += [Check("max_longitudinal_grip_ratio", metrics["max_longitudinal_grip_ratio"], 1.0, "<"),
               Check("max_lateral_slip_mm_s", metrics["max_lateral_slip_mm_s"], 1e-6, "<")]
    # centring steps (brief 4)
    for number, (t_step, initial, target) in enumerate(steps, start=1):
        checks += _step_checks(trace, number, t_step, initial, target, metrics)
    # running: drive enabled, the belt inside its window
    running = trace.window(events["at_speed"], events["stop"])
    metrics |= {"max_lateral_excursion_running_mm": float(np.max(np.abs(running["belt_lateral_mm"] - BELT_CENTRE_MM)))}
    checks += [Check("drive_enabled_while_running", float(np.min(running["DriveEnable"])), 0.5, ">")]
    return metrics, checks + _end_checks(trace, events, stopped, released, metrics)


def _end_checks(trace: Trace, events: dict[str, float], stopped: float | None, released: float | None,
                metrics: dict) -> list[Check]:
    """Stop and release."""
    end = trace.window(events["end"] - 0.5)
    slack = float(max(np.max(end["force_belt_ext_n"]), np.max(end["force_belt_int_n"]))) / N_PER_KN
    metrics |= {"stop_duration_s": float("inf") if stopped is None else stopped - events["stop"],
                "release_duration_s": float("inf") if released is None else released - events["release"],
                "final_force_kN": slack, "final_state": int(end["StateCode"][-1])}
    return [Check("stopped", float(stopped is not None), 0.5, ">"),
            Check("released", float(released is not None), 0.5, ">"),
            Check("final_force_kN", slack, SLACK_KN, "<"),
            Check("tension_done_cleared", float(end["TensionDone"][-1]), 0.5, "<")]


def _step_checks(trace: Trace, number: int, t_step: float, initial: float, target: float,
                 metrics: dict) -> list[Check]:
    window = trace.window(t_step - STEP_INITIAL_WINDOW_S, t_step + STEP_OBSERVE_S)
    before = window.window(t_step - STEP_INITIAL_WINDOW_S, t_step)
    start_mm = float(np.mean(before["belt_lateral_mm"]))
    m = step_metrics(window.t_s, window["belt_lateral_mm"], t_step, start_mm, target, STEP_FINAL_WINDOW_S)
    prefix = f"step_{number}"
    metrics |= {f"{prefix}_from_mm": initial, f"{prefix}_to_mm": target, f"{prefix}_initial_mm": start_mm,
                f"{prefix}_overshoot_pct": m.overshoot_pct, f"{prefix}_settling_time_5pct_s": m.settling_time_5pct_s,
                f"{prefix}_steady_state_error_mm": m.steady_state_error}
    return [Check(f"{prefix}_overshoot_pct", m.overshoot_pct, OVERSHOOT_LIMIT_PCT, "<"),
            Check(f"{prefix}_settling_time_5pct_s", m.settling_time_5pct_s, SETTLING_LIMIT_S, "<="),
            Check(f"{prefix}_steady_state_error_mm", m.steady_state_error, STEADY_ERROR_LIMIT_MM, "abs<")]


def _decimated(trace: Trace) -> Trace:
    return trace.decimated(DECIMATION)


SCENARIOS = (
    Scenario("mission", "the demo: enable, tension, 150 km/h, tyre load, centring steps, stop, release", mission),
)
