"""The campaign scenario: a whole short bench run, and the scenario names a sweep knows.

`tension-spin-centre`: from power-up, the tensioning of brief 4.2, a tyre on
the belt, the first spin-up to 150 km/h (nothing learned: the application
holds the drive at its learning speed until it has learned the bench's
zero-drift misalignment), the centring settled, a 1 mm step of the lateral
reference, then the belt stopped, released, tensioned again and spun up a
second time with what was learned; about 250 s of virtual time. It is built
from the pieces the application's scenarios use (sil/scenarios/bench.py) and
judged by the requirements of a robust application (docs/uncertainty.md),
on the plant's true signals:

    tension_done, force_ext/int_error_kN   40 kN +- 5 % each after TensionDone
    peak_force_kN, peak_stress_MPa         under the over-force trip (69.5 kN) and
                                           the proof stress less the 10 MPa margin
    first_spin_excursion_mm                +-1.5 mm of the reference (nothing learned)
    spin_excursion_mm                      +-1 mm on the second spin-up (learned)
    max_excursion_mm                       +-4 mm whenever the belt turns
    time_to_speed_s, learning_s            150 km/h within 90 s of the request, at
                                           most 60 s of it held for learning
    overshoot_pct, settling_time_5pct_s    the centring step: < 5 %, settled within 30 s
    steady_state_error_mm                  mean of the last 5 s within 0.05 mm
    min_edge_stretch_mm                    no belt edge slack while the belt turns
    min_total_reaction_kN                  the total belt reaction (the grip) within
                                           10 % of 2 x 40 kN while the belt turns
    drive_enabled, fault_word              the drive never stopped, no fault latched

A run where the application reports the belt out of reach (StatusWord bit
15: the zero-drift point lies beyond +-4 mm or the stress and taut-edge
budget) is a refusal: `metrics["refused"]` is set and it is judged by what a
refusal must do instead (no fault, the belt within +-4 mm, the speed never
above the learning speed's margin, the drive brought to a stop); a sweep
counts such runs apart. The tyre load and slip come from the active variation
(sil/scenarios/variation.py), TYRE_LOAD_N and TYRE_SLIP_DEG by default.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from sil.metrics import step_metrics
from sil.plc import PlcLibrary
from sil.rig import Rig
from sil.scenarios import SCENARIOS, Check, Scenario, ScenarioResult, get_scenario
from sil.plant import build_plant
from sil.scenarios.bench import (BELT_CENTRE_MM, LEARN_SPEED_MARGIN_KM_H, LEARNING_LIMIT_S, N_PER_KN, PRELOAD_KN,
                                 SPEED_TIMEOUT_S, STATE_CODES, STRESS_LIMIT_MPA, TENSIONING_TIMEOUT_S,
                                 TOTAL_REACTION_MIN_KN, TURNING_KM_H, bench_plant_params, bench_rig, km_h_to_rpm,
                                 run_until_output, spin, status_seen, status_time_s, tension, turning, window_mean)
from sil.scenarios.variation import Variation, current_variation, merge_overrides, varied
from sil.trace import Trace

NAME = "tension-spin-centre"
START_AT_S = 0.5
HOLD_S = 1.0  # tension judged over this time after TensionDone
SPEED_KM_H = 150.0  # brief 1
SPIN_S = 30.0  # the operator's set-point ramp 0 -> 150 km/h
SETTLE_S = 20.0  # after reaching speed, before the step (the loop settles in about 5 s)
STEP_MM = -1.0  # towards the internal side
OBSERVE_S = 35.0
FINAL_WINDOW_S = 5.0
BEFORE_STEP_S = 2.0  # the step starts from the mean of this time before it
STOP_TIMEOUT_S = 30.0
RELEASE_TIMEOUT_S = 40.0
REQUEST_PULSE_S = 0.2
SECOND_SPIN_OBSERVE_S = 5.0
TYRE_LOAD_N = 5000.0  # a moderate load (the bench takes up to 10 kN)
TYRE_SLIP_DEG = 2.0  # free-rolling tyre at a small drift angle
TYRE_MU_Y = 0.5  # lateral force coefficient at that angle
TYRE_MU_X = 0.015  # rolling resistance
FORCE_TOLERANCE_KN = 0.05 * PRELOAD_KN  # +-5 %, as the tensioning scenario
OVER_FORCE_TRIP_KN = 69.5  # ST_BenchParameters.OverForceTrip_N
FIRST_SPIN_WINDOW_MM = 1.5  # nothing learned yet
SPIN_WINDOW_MM = 1.0  # learned
ALWAYS_WINDOW_MM = 4.0
OVERSHOOT_LIMIT_PCT = 5.0  # brief 4
SETTLING_LIMIT_S = 30.0
STEADY_ERROR_LIMIT_MM = 0.05
SPEED_REACHED = 0.99
OLD_BELT_MISALIGNMENT_MM, NEW_BELT_MISALIGNMENT_MM = 1.45, 1.9  # corner-belt-change: the source's belt, then one
LEARNED_SHIFT_TOLERANCE_MM = 0.05  # at the set's end; the learned shift within the centring's steady error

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
    for name, value in (("tyre_slip_angle_deg", slip_deg), ("tyre_mu_x", TYRE_MU_X), ("tyre_mu_y", TYRE_MU_Y)):
        rig.set_plant_input(name, value)
    rig.set_input("HmiTyreLoad_kN", max(tyre_load_n, 0.0) / N_PER_KN)
    rig.set_plant_input("tyre_fz_n", tyre_load_n)
    events = {"tensioned": done_at, "spin": rig.time_s}
    reached = _spin_up(rig)
    refused = status_seen(rig.trace.window(events["spin"]), "OUT_OF_REACH")
    if not refused:
        events["at_speed"] = rig.time_s
        rig.run(SETTLE_S)
        events["step"] = rig.time_s
        rig.set_input("HmiCentrePosition_mm", BELT_CENTRE_MM + STEP_MM)
        rig.run(OBSERVE_S)
        events["stop"] = rig.time_s
        rig.set_plant_input("tyre_fz_n", 0.0)  # the tyre off before the belt goes slack
        rig.set_input("HmiCentrePosition_mm", BELT_CENTRE_MM)
        _stop_release_tension(rig, events)
        rig.set_plant_input("tyre_fz_n", tyre_load_n)
        events["second_spin"] = rig.time_s
        second_reached = _spin_up(rig)
        rig.run(SECOND_SPIN_OBSERVE_S)
        events["end"] = rig.time_s
    else:  # the application found it cannot centre this belt: it must have stopped it, tripping nothing
        rig.run_until(events["spin"] + SPEED_TIMEOUT_S)
        events["end"] = rig.time_s
    trace = rig.trace
    metrics, checks = _common(trace, events, duration, done_at)
    metrics["tyre_load_n"] = tyre_load_n
    metrics["refused"] = refused
    if refused:
        checks += _refusal_checks(trace, events, metrics)
    else:
        checks += _robust_checks(trace, events, reached, second_reached, metrics)
    return ScenarioResult(NAME, metrics, checks, trace, PLOT_GROUPS)


def _spin_up(rig: Rig) -> float | None:
    """The operator's set-point ramp to 150 km/h; the time the belt reached it, or None (refused or too slow)."""
    started = rig.time_s
    spin(rig, km_h_to_rpm(SPEED_KM_H), SPIN_S)
    if status_seen(rig.trace.window(started), "OUT_OF_REACH"):
        return None
    if rig.plant_value("belt_speed_km_h") >= SPEED_REACHED * SPEED_KM_H:
        return rig.time_s
    return run_until_output(rig, "RollerSpeed_rpm", lambda v: v >= SPEED_REACHED * km_h_to_rpm(SPEED_KM_H),
                            started + SPEED_TIMEOUT_S - rig.time_s)


def _stop_release_tension(rig: Rig, events: dict[str, float], tension_again: bool = True) -> None:
    """Belt stopped, tension released, tensioned again (the learned misalignment is kept)."""
    rig.set_plant_input("roller_speed_ref_rpm", 0.0)
    run_until_output(rig, "RollerSpeed_rpm", lambda v: abs(v) < 1.0, STOP_TIMEOUT_S)
    rig.run(1.0)
    rig.set_input("HmiStartStop", False)
    rig.set_input("HmiRelease", True)
    rig.run(REQUEST_PULSE_S)
    rig.set_input("HmiRelease", False)
    run_until_output(rig, "StateCode", lambda v: v == STATE_CODES["READY"], RELEASE_TIMEOUT_S)
    events["retension"] = rig.time_s
    if tension_again:
        tension(rig, TENSIONING_TIMEOUT_S)
        rig.run(HOLD_S)


def _common(trace: Trace, events: dict[str, float], duration: float | None, done_at: float) -> tuple[dict, list]:
    judged = (done_at, done_at + HOLD_S)
    force_ext = window_mean(trace, "force_belt_ext_n", *judged) / N_PER_KN
    force_int = window_mean(trace, "force_belt_int_n", *judged) / N_PER_KN
    turned = turning(trace.window(events["spin"]))
    metrics = {f"event_{name}_s": t for name, t in events.items()}
    metrics |= {
        "tension_done": duration is not None,
        "tensioning_s": float("inf") if duration is None else duration,
        "force_ext_kN": force_ext,
        "force_int_kN": force_int,
        "peak_force_kN": float(max(np.max(trace["force_belt_ext_n"]), np.max(trace["force_belt_int_n"]))) / N_PER_KN,
        "peak_stress_MPa": float(np.max(trace["belt_stress_mpa"])),
        "max_excursion_mm": _excursion(turned),
        "fault_word": int(np.bitwise_or.reduce(trace["FaultWord"].astype(np.int64))),
        "learned_zero_drift_mm": float(trace["ZeroDriftDifference_mm"][-1]),
        "learned_uncertainty_mm": float(trace["ZeroDriftUncertainty_mm"][-1]),
    }
    checks = [
        Check("tension_done", float(metrics["tension_done"]), 0.5, ">"),
        Check("force_ext_error_kN", force_ext - PRELOAD_KN, FORCE_TOLERANCE_KN, "abs<"),
        Check("force_int_error_kN", force_int - PRELOAD_KN, FORCE_TOLERANCE_KN, "abs<"),
        Check("peak_force_kN", metrics["peak_force_kN"], OVER_FORCE_TRIP_KN, "<"),
        Check("peak_stress_MPa", metrics["peak_stress_MPa"], STRESS_LIMIT_MPA, "<"),
        Check("max_excursion_mm", metrics["max_excursion_mm"], ALWAYS_WINDOW_MM, "<"),
        Check("fault_word", float(metrics["fault_word"]), 0.0, "<="),
    ]
    return metrics, checks


def _excursion(window: Trace) -> float:
    return float(np.max(np.abs(window["belt_lateral_mm"] - BELT_CENTRE_MM))) if len(window) else 0.0


def _robust_checks(trace: Trace, events: dict[str, float], reached: float | None, second: float | None,
                   metrics: dict) -> list[Check]:
    first_spin = trace.window(events["spin"], events["step"])
    observed = trace.window(events["step"] - BEFORE_STEP_S, events["stop"])
    step = step_metrics(observed.t_s, observed["belt_lateral_mm"], events["step"],
                        float(np.mean(trace.window(events["step"] - BEFORE_STEP_S, events["step"])["belt_lateral_mm"])),
                        BELT_CENTRE_MM + STEP_MM, FINAL_WINDOW_S)
    second_spin = trace.window(events["second_spin"])
    turned = turning(trace.window(events["spin"]))
    enabled = trace.window(events["spin"], events["stop"])  # the operator stops the belt after the step
    learning_s = status_time_s(first_spin, "LEARNING", where=first_spin["DriveEnable"] > 0.5)
    metrics |= {
        "time_to_speed_s": float("inf") if reached is None else reached - events["spin"],
        "second_time_to_speed_s": float("inf") if second is None else second - events["second_spin"],
        "learning_s": learning_s,
        "first_spin_excursion_mm": _excursion(first_spin),
        "spin_excursion_mm": _excursion(second_spin),
        "final_speed_km_h": float(trace["belt_speed_km_h"][-1]),
        "overshoot_pct": step.overshoot_pct,
        "settling_time_5pct_s": step.settling_time_5pct_s,
        "steady_state_error_mm": step.steady_state_error,
        "min_edge_stretch_mm": float(np.min(turned["belt_edge_stretch_min_mm"])),
        "min_total_reaction_kN": float(np.min(turned["force_belt_ext_n"] + turned["force_belt_int_n"])) / N_PER_KN,
        "min_side_reaction_kN": float(min(np.min(turned["force_belt_ext_n"]),
                                          np.min(turned["force_belt_int_n"]))) / N_PER_KN,
    }
    return [
        Check("time_to_speed_s", metrics["time_to_speed_s"], SPEED_TIMEOUT_S, "<="),
        Check("learning_s", learning_s, LEARNING_LIMIT_S, "<="),
        Check("first_spin_excursion_mm", metrics["first_spin_excursion_mm"], FIRST_SPIN_WINDOW_MM, "<"),
        Check("spin_excursion_mm", metrics["spin_excursion_mm"], SPIN_WINDOW_MM, "<"),
        Check("second_time_to_speed_s", metrics["second_time_to_speed_s"], SPEED_TIMEOUT_S, "<="),
        Check("final_speed_km_h", metrics["final_speed_km_h"], SPEED_KM_H * SPEED_REACHED, ">"),
        Check("overshoot_pct", step.overshoot_pct, OVERSHOOT_LIMIT_PCT, "<"),
        Check("settling_time_5pct_s", step.settling_time_5pct_s, SETTLING_LIMIT_S, "<="),
        Check("steady_state_error_mm", step.steady_state_error, STEADY_ERROR_LIMIT_MM, "abs<"),
        Check("min_edge_stretch_mm", metrics["min_edge_stretch_mm"], 0.0, ">"),
        Check("min_total_reaction_kN", metrics["min_total_reaction_kN"], TOTAL_REACTION_MIN_KN, ">"),
        Check("drive_enabled", float(np.min(enabled["DriveEnable"])), 0.5, ">"),
    ]


def _refusal_checks(trace: Trace, events: dict[str, float], metrics: dict) -> list[Check]:
    after = trace.window(events["spin"])
    metrics |= {"max_speed_km_h": float(np.max(after["belt_speed_km_h"])),
                "final_speed_km_h": float(after["belt_speed_km_h"][-1])}
    return [
        Check("refusal_reported", 1.0, 0.5, ">"),
        Check("max_speed_km_h", metrics["max_speed_km_h"], LEARN_SPEED_MARGIN_KM_H, "<"),
        Check("final_speed_km_h", metrics["final_speed_km_h"], TURNING_KM_H, "<"),
    ]


@dataclass(frozen=True)
class Corner:
    """A corner of the uncertainty set (docs/uncertainty.md) as a named scenario."""

    name: str
    what: str
    plant: dict


STIFF, SOFT = 1.2 * 55.0e6, 0.5 * 55.0e6  # belt.stiffness_n_per_m at the set's ends
CORNERS = (
    Corner("corner-low-supply", "115 bar with the largest misalignment (1.9 mm) and the stiffest belt",
           {"supply": {"supply_pressure_bar": 115.0},
            "belt": {"structural_misalignment_mm": 1.9, "stiffness_n_per_m": STIFF}}),
    Corner("corner-frame-contact", "the drift law from the travels past contact, misalignment 1.0 mm at 160 bar",
           {"supply": {"supply_pressure_bar": 160.0}, "belt": {"drift_frame": "contact",
                                                              "structural_misalignment_mm": 1.0}}),
    Corner("corner-frame-raw", "the drift law from the raw positions: zero drift out of reach, a refusal",
           {"belt": {"drift_frame": "raw", "structural_misalignment_mm": 1.9}}),
    Corner("corner-soft-belt", "the softest belt (0.5 x stiffness: its tension builds slowest) at 1.9 mm",
           {"belt": {"stiffness_n_per_m": SOFT, "structural_misalignment_mm": 1.9}}),
    Corner("corner-stiff-belt", "the stiffest belt (1.2 x) at 1.0 mm and 115 bar",
           {"supply": {"supply_pressure_bar": 115.0},
            "belt": {"stiffness_n_per_m": STIFF, "structural_misalignment_mm": 1.0}}),
)


def corner_scenario(corner: Corner):
    def play(plc: PlcLibrary) -> ScenarioResult:
        outer = current_variation()
        with varied(replace(outer, plant=merge_overrides(outer.plant, corner.plant))):
            result = tension_spin_centre(plc)
        return replace(result, scenario=corner.name)
    return play


def belt_change(plc: PlcLibrary) -> ScenarioResult:
    """A belt learned, then changed for one whose zero drift sits 0.45 mm further (1.9 mm): the
    operator declares it, and the first spin-up of the new belt learns anew (nothing carried over)."""
    old_belt = {"belt": {"structural_misalignment_mm": OLD_BELT_MISALIGNMENT_MM}}
    with varied(Variation(plant=merge_overrides(current_variation().plant, old_belt))):
        rig = bench_rig(plc)
    rig.run_until(START_AT_S)
    tension(rig, TENSIONING_TIMEOUT_S)
    rig.run(HOLD_S)
    _spin_up(rig)
    rig.run(SETTLE_S)
    old_learned = rig.output("ZeroDriftDifference_mm")
    events = {"stop": rig.time_s}
    _stop_release_tension(rig, events, tension_again=False)
    new_bench = bench_plant_params({"belt": {"structural_misalignment_mm": NEW_BELT_MISALIGNMENT_MM}})
    rig.p[:] = build_plant(new_bench).params
    rig.set_input("HmiBeltChanged", True)
    rig.run(REQUEST_PULSE_S)
    rig.set_input("HmiBeltChanged", False)
    forgotten = rig.output("MisalignmentLearned") < 0.5
    tension(rig, TENSIONING_TIMEOUT_S)
    rig.run(HOLD_S)
    events["spin"] = rig.time_s
    reached = _spin_up(rig)
    rig.run(SETTLE_S)
    trace = rig.trace
    first_spin = trace.window(events["spin"])
    learning_s = status_time_s(first_spin, "LEARNING", where=first_spin["DriveEnable"] > 0.5)
    shift = rig.output("ZeroDriftDifference_mm") - old_learned
    metrics = {"old_zero_drift_mm": old_learned, "new_zero_drift_mm": rig.output("ZeroDriftDifference_mm"),
               "zero_drift_shift_mm": shift, "learning_s": learning_s, "first_spin_excursion_mm": _excursion(first_spin),
               "time_to_speed_s": float("inf") if reached is None else reached - events["spin"],
               "fault_word": int(np.bitwise_or.reduce(trace["FaultWord"].astype(np.int64))),
               "contact_difference_mm": new_bench.belt.contact_ext_mm - new_bench.belt.contact_int_mm}
    checks = [
        Check("forgotten_on_belt_change", float(forgotten), 0.5, ">"),
        Check("relearned", rig.output("MisalignmentLearned"), 0.5, ">"),
        Check("learned_shift_error_mm", shift - (NEW_BELT_MISALIGNMENT_MM - OLD_BELT_MISALIGNMENT_MM),
              LEARNED_SHIFT_TOLERANCE_MM, "abs<"),
        Check("learning_s", learning_s, LEARNING_LIMIT_S, "<="),
        Check("first_spin_excursion_mm", metrics["first_spin_excursion_mm"], FIRST_SPIN_WINDOW_MM, "<"),
        Check("time_to_speed_s", metrics["time_to_speed_s"], SPEED_TIMEOUT_S, "<="),
        Check("fault_word", float(metrics["fault_word"]), 0.0, "<="),
    ]
    return ScenarioResult("corner-belt-change", metrics, checks, trace, PLOT_GROUPS)


CAMPAIGN_SCENARIOS = {NAME: Scenario(NAME, "tension, learn and spin to 150 km/h with a tyre, 1 mm centring step, "
                                           "stop, release, tension and spin again (~250 s)",
                                     tension_spin_centre),
                      **{c.name: Scenario(c.name, f"tension-spin-centre at a corner of the uncertainty set: {c.what}",
                                          corner_scenario(c)) for c in CORNERS},
                      "corner-belt-change": Scenario("corner-belt-change", "a new belt declared: what was learned is "
                                                     "forgotten, the first spin-up learns anew", belt_change)}


def resolve_scenario(name: str) -> Scenario:
    """A campaign scenario, a registered one, or a scenario file."""
    if name in CAMPAIGN_SCENARIOS and name not in SCENARIOS:
        return CAMPAIGN_SCENARIOS[name]
    return get_scenario(name)
