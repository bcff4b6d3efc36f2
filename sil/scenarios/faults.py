"""Safe states, each cause in turn, and recovery after acknowledge.

These are the control system's duties (docs/application.md); the
hardwired emergency-stop chain is the bench's safety function and enters
the PLC only as an input. Each scenario tensions the belt, runs it (most at
40 km/h), makes one thing go wrong, checks the state the PLC takes over
the next seconds on the plant's true signals, removes the cause,
acknowledges and checks that the machine is back in operation.

Common checks while the fault lasts: the fault word carries the cause's
bit, the drive enable drops within DRIVE_STOP_S, and the belt keeps its
tension (never released while it may turn): each true belt reaction stays
above KEEP_TENSION_KN.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from sil.io.codec import TYPE_CODES, read_raw
from sil.plant.model import X_ETA
from sil.plant.params import A_CONTACT, A_FS, P_ACT_EXT, P_ACT_INT
from sil.plc import PlcLibrary
from sil.rig import Rig
from sil.scenarios.base import Check, ScenarioResult
from sil.scenarios.bench import (BELT_CENTRE_MM, N_PER_KN, POLL_S, STATE_CODES, bench_plant_params, bench_rig,
                                 has_fault, km_h_to_rpm, spin, tension)
from sil.trace import Trace

RUN_SPEED_KM_H = 40.0
SPIN_UP_S = 8.0
STEADY_S = 5.0  # running steadily before the fault
FAULT_OBSERVE_S = 10.0  # the safe state is watched this long
DRIVE_STOP_S = 0.01  # the drive enable drops within this of the detection (ten scans)
DETECT_S = 0.5  # a cause is detected within this (a frozen transducer: its 0.2 s stale time)
KEEP_TENSION_KN = 30.0  # each belt reaction stays above this (the grip needs 3 Fz = 30 kN in all, brief 2)
RECOVER_S = 5.0  # after acknowledge, the machine is back within this
STOPPED_KM_H = 0.5
ACK_PULSE_S = 0.1
WINDOW_MM = 5.0  # ST_BenchParameters.LateralWindow_mm
MAX_FORCE_KN = 69.5  # ST_BenchParameters.OverForceTrip_N
RELIEVED_KN = 63.5  # ThrustBudget_N - RELIEF_MARGIN_N, with one scan's overshoot
MISALIGNMENT_KEPT_MM = 0.05  # the relief moves both pistons alike: the belt's course stays
SENSOR_OFFSET_BAR = 21.0  # a drifted transducer: +10.6 kN on an estimate
BELT_SHORTENING_MM = 0.55  # the belt reacts 0.55 mm earlier on both sides (a roller grown hot): +15 kN each
JAMMED_STATIC_FRICTION_N = 1.0e7  # a seized piston
WET_TYRE = {"tyre_fz_n": 10000.0, "tyre_mu_y": 1.5, "contact_wet": 1.0}  # 15 kN sideways on a wet belt
NO_TYRE = {"tyre_fz_n": 0.0, "tyre_mu_y": 0.0, "contact_wet": 0.0}
HALT_OBSERVE_S = 10.0
HALT_SPEED_KM_H = 150.0

PLOT_GROUPS = [
    ("belt reaction [N]", ["force_belt_ext_n", "force_belt_int_n"]),
    ("belt lateral [mm]", ["belt_lateral_mm"]),
    ("belt speed [km/h]", ["belt_speed_km_h"]),
    ("state / drive", ["StateCode", "DriveEnable"]),
]


@dataclass
class FaultCase:
    """One cause: how to make it happen and go away, and what the PLC must do."""

    name: str
    description: str
    bits: tuple[str, ...]  # fault word bits that must latch (none: not a fault, e.g. ENABLE dropped)
    inject: Callable[[Rig], None]
    remove: Callable[[Rig], None]
    expect_state: str = "FAULT"
    on_trip: Callable[[Rig], None] | None = None  # done the moment the PLC has reacted
    detect_s: float = DETECT_S
    belt_running: bool = True
    speed_km_h: float = RUN_SPEED_KM_H
    spin_s: float = SPIN_UP_S
    recover_state: str = "TENSIONED"
    extra: Callable[[Rig, Trace, float], list[Check]] = field(default=lambda rig, trace, t: [])


def running_rig(plc: PlcLibrary, speed_km_h: float = RUN_SPEED_KM_H, spin_s: float = SPIN_UP_S) -> Rig:
    rig = bench_rig(plc)
    rig.run(0.5)
    tension(rig)
    rig.run(1.0)
    spin(rig, km_h_to_rpm(speed_km_h), spin_s)
    rig.run(STEADY_S)
    return rig


def acknowledge(rig: Rig) -> None:
    rig.set_input("HmiAcknowledge", True)
    rig.run(ACK_PULSE_S)
    rig.set_input("HmiAcknowledge", False)


def _first(t_s: np.ndarray, mask: np.ndarray) -> float:
    hits = np.nonzero(mask)[0]
    return float(t_s[hits[0]]) if len(hits) else float("inf")


def play(plc: PlcLibrary, case: FaultCase) -> ScenarioResult:
    rig = running_rig(plc, case.speed_km_h, case.spin_s) if case.belt_running else _tensioned_still(plc)
    t_fault = rig.time_s
    case.inject(rig)
    reacted = _run_until_reaction(rig, case, t_fault)
    if case.on_trip is not None and reacted is not None:
        case.on_trip(rig)
    rig.run_until(t_fault + FAULT_OBSERVE_S)
    during = rig.trace.window(t_fault)
    states = during["StateCode"]
    words = during["FaultWord"]
    expected = STATE_CODES[case.expect_state]
    detected_at = _first(during.t_s, states == expected)
    drive_off_at = _first(during.t_s, during["DriveEnable"] < 0.5)
    min_force = float(min(np.min(during["force_belt_ext_n"]), np.min(during["force_belt_int_n"]))) / N_PER_KN
    checks = [
        Check("detection_s", detected_at - t_fault, case.detect_s, "<="),
        Check("drive_stop_after_detection_s", drive_off_at - detected_at, DRIVE_STOP_S, "<="),
        Check("min_belt_force_kN", min_force, KEEP_TENSION_KN, ">"),
        Check("max_belt_force_kN", float(max(np.max(during["force_belt_ext_n"]),
                                           np.max(during["force_belt_int_n"]))) / N_PER_KN, MAX_FORCE_KN, "<"),
        Check("state_kept", float(np.all(states[during.t_s >= detected_at] == expected)), 0.5, ">"),
    ]
    for bit in case.bits:
        present = np.array([has_fault(w, bit) for w in words])
        first = _first(during.t_s, present)
        kept = bool(np.all(present[during.t_s >= first])) and first - t_fault <= case.detect_s
        checks.append(Check(f"fault_bit_{bit.lower()}", float(kept), 0.5, ">"))
    checks += case.extra(rig, during, detected_at)
    case.remove(rig)
    rig.run(1.0)
    t_ack = rig.time_s
    if case.bits:
        acknowledge(rig)
    rig.run(RECOVER_S)
    after = rig.trace.window(t_ack + ACK_PULSE_S + RECOVER_S / 2.0)
    recovered = float(np.all(after["StateCode"] == STATE_CODES[case.recover_state]))
    checks.append(Check("recovered", recovered, 0.5, ">"))
    checks.append(Check("fault_word_after_ack", float(np.max(after["FaultWord"])), 0.0, "<="))
    if case.recover_state == "TENSIONED":
        checks.append(Check("drive_enabled_after_ack", float(np.min(after["DriveEnable"])), 0.5, ">"))
    metrics = {
        "fault_at_s": t_fault,
        "detection_s": detected_at - t_fault,
        "drive_stop_after_detection_s": drive_off_at - detected_at,
        "min_belt_force_kN": min_force,
        "fault_word": int(np.max(words)),
        "state_during": sorted({int(s) for s in states}),
        "speed_after_km_h": float(during["belt_speed_km_h"][-1]),
        "max_lateral_excursion_mm": float(np.max(np.abs(during["belt_lateral_mm"] - BELT_CENTRE_MM))),
        "state_after_ack": int(after["StateCode"][-1]),
    }
    return ScenarioResult(case.name, metrics, checks, rig.trace, PLOT_GROUPS)


def _run_until_reaction(rig: Rig, case: FaultCase, t_fault: float) -> float | None:
    """Advance until the PLC has taken the expected state (or the observation ends)."""
    expected = STATE_CODES[case.expect_state]
    while rig.time_s < t_fault + FAULT_OBSERVE_S:
        rig.run(POLL_S)
        if rig.output("StateCode") == expected:
            return rig.time_s
    return None


def _tensioned_still(plc: PlcLibrary) -> Rig:
    rig = bench_rig(plc)
    rig.run(0.5)
    tension(rig)
    rig.run(1.0)
    return rig


# -- the expectations beyond the common ones --------------------------------------------------------

def _centring_frozen(rig: Rig, during: Trace, t_fault: float) -> list[Check]:
    late = during.window(t_fault + 0.05)
    spread = float(np.max(late["RefExt_mm"]) - np.min(late["RefExt_mm"]))
    spread = max(spread, float(np.max(late["RefInt_mm"]) - np.min(late["RefInt_mm"])))
    return [Check("reference_change_mm", spread, 0.001, "<"),
            Check("centring_stopped", float(np.max(late["CentringRunning"])), 0.5, "<")]


def _belt_stops(rig: Rig, during: Trace, t_fault: float) -> list[Check]:
    return [Check("speed_after_km_h", float(during["belt_speed_km_h"][-1]), STOPPED_KM_H, "<")]


def _both_locked(rig: Rig, during: Trace, t_fault: float) -> list[Check]:
    late = during.window(t_fault + 0.05)
    return [Check("locks_open", float(np.max(late["LockOpenExt"]) + np.max(late["LockOpenInt"])), 0.5, "<")]


def _ext_locked(rig: Rig, during: Trace, t_fault: float) -> list[Check]:
    late = during.window(t_fault + 0.05)
    return [Check("ext_lock_open", float(np.max(late["LockOpenExt"])), 0.5, "<"),
            Check("ext_valve_pct", float(np.max(np.abs(late["u.valve_ext_pct"]))), 0.0, "<=")]


def _relieved(rig: Rig, during: Trace, t_fault: float) -> list[Check]:
    end = during.window(during.t_s[-1] - 1.0)
    highest = float(max(np.mean(end["ForceExt_kN"]), np.mean(end["ForceInt_kN"])))
    course = float(np.max(np.abs(during["misalignment_mm"] - during["misalignment_mm"][0])))
    return [Check("relieved_estimate_kN", highest, RELIEVED_KN, "<="),
            Check("misalignment_change_mm", course, MISALIGNMENT_KEPT_MM, "<")]


def _held(rig: Rig, during: Trace, t_fault: float) -> list[Check]:
    late = during.window(t_fault + 0.05)
    moved = max(float(np.ptp(late["RefExt_mm"])), float(np.ptp(late["RefInt_mm"])))
    return [Check("reference_change_mm", moved, 0.001, "<"), *_belt_stops(rig, during, t_fault)]


def _set(**values):
    def action(rig: Rig) -> None:
        for name, value in values.items():
            rig.set_input(name, value)
    return action


def _inject(signal: str, mode: str, a: float = 0.0):
    def action(rig: Rig) -> None:
        rig.inject_fault(signal, mode, a)
    return action


def _freeze(signal: str):
    """The terminal keeps reporting the value it has now."""
    def action(rig: Rig) -> None:
        slot = rig.layout.slot(signal)
        raw = read_raw(rig.plc.input_image, slot.offset, TYPE_CODES[slot.signal.iec_type])
        rig.inject_fault(signal, "stuck_raw", raw)
    return action


def _all(*actions):
    def action(rig: Rig) -> None:
        for each in actions:
            each(rig)
    return action


def _heal(signal: str):
    def action(rig: Rig) -> None:
        rig.inject_fault(signal, "none")
    return action


def _belt_contact_shift(shift_mm: float):
    """Both contact positions shifted from the bench's (a belt that shrank, a roller grown hot): the
    same piston positions then stretch the belt more on both sides, the misalignment unchanged.
    The over-force case needs it: a pressure transducer's drift alone no longer makes an
    over-force, since the split of dxi_ref holds the belt straight at 46.6 kN, 23 kN under the
    trip; 0.55 mm puts the external side at 61 kN, and the transducer's drift makes 72 kN of it."""
    def action(rig: Rig) -> None:
        belt = bench_plant_params().belt  # the bench of this run, variation included
        rig.p[P_ACT_EXT + A_CONTACT] = 1e-3 * (belt.contact_ext_mm + shift_mm)
        rig.p[P_ACT_INT + A_CONTACT] = 1e-3 * (belt.contact_int_mm + shift_mm)
    return action


def _plant(values: dict):
    def action(rig: Rig) -> None:
        for name, value in values.items():
            rig.set_plant_input(name, value)
    return action


def _recentre(rig: Rig) -> None:
    """The belt stopped: the technician sets it back on centre."""
    rig.x[X_ETA] = BELT_CENTRE_MM


def _jam(rig: Rig) -> None:
    rig.p[P_ACT_EXT + A_FS] = JAMMED_STATIC_FRICTION_N


def _unjam(rig: Rig) -> None:
    rig.p[P_ACT_EXT + A_FS] = rig.plant.params[P_ACT_EXT + A_FS]


CASES: dict[str, FaultCase] = {c.name: c for c in (
    FaultCase("fault-estop", "emergency-stop chain opens with the belt running", ("ESTOP",),
              _set(EStopOk=False), _set(EStopOk=True), extra=lambda r, d, t: _both_locked(r, d, t) + _belt_stops(r, d, t)),
    FaultCase("fault-pressure-wire-break", "external thrust-chamber transducer: wire break, belt running",
              ("PRESSURE_UP_EXT",), _set(PressUpExtError=True), _set(PressUpExtError=False),
              extra=lambda r, d, t: _centring_frozen(r, d, t) + _belt_stops(r, d, t)),
    FaultCase("fault-pressure-stale", "internal rod-chamber transducer frozen at its value, belt running",
              ("PRESSURE_DW_INT",), _freeze("PressDwIntRaw"), _heal("PressDwIntRaw"),
              extra=lambda r, d, t: _belt_stops(r, d, t)),
    FaultCase("fault-micrometer", "micrometer channel error, belt running", ("MICROMETER",),
              _set(MicrometerError=True), _set(MicrometerError=False),
              extra=lambda r, d, t: _centring_frozen(r, d, t) + _belt_stops(r, d, t)),
    FaultCase("fault-speed-sensor", "roller speed channel error, belt running", ("ROLLER_SPEED",),
              _set(RollerSpeedError=True), _set(RollerSpeedError=False),
              extra=lambda r, d, t: _centring_frozen(r, d, t) + _belt_stops(r, d, t)),
    FaultCase("fault-position-sensor", "external position transducer error, belt running", ("POSITION_EXT",),
              _set(PosExtError=True), _set(PosExtError=False),
              extra=lambda r, d, t: _ext_locked(r, d, t) + _belt_stops(r, d, t)),
    FaultCase("fault-overforce", "a belt tighter by 0.55 mm (61 kN held on the external side) and the external "
              "pressure transducer drifted +21 bar: estimated over-force at 150 km/h", ("OVERSTRESS", "OVERFORCE_EXT"),
              _all(_belt_contact_shift(-BELT_SHORTENING_MM), _inject("PressUpExtRaw", "offset", SENSOR_OFFSET_BAR)),
              _all(_belt_contact_shift(0.0), _heal("PressUpExtRaw")),
              speed_km_h=HALT_SPEED_KM_H, spin_s=30.0, extra=lambda r, d, t: _relieved(r, d, t) + _belt_stops(r, d, t)),
    FaultCase("fault-lateral", "wet belt, tyre pushing sideways: the belt leaves its window", ("LATERAL",),
              _plant(WET_TYRE), _recentre, on_trip=_plant(NO_TYRE), detect_s=FAULT_OBSERVE_S,
              extra=lambda r, d, t: _belt_stops(r, d, t)),
    FaultCase("fault-communication", "a stale input frame from the bench's I/O node, belt running",
              ("COMMUNICATION",), _set(CommStatus=1), _set(CommStatus=0),
              extra=lambda r, d, t: _centring_frozen(r, d, t) + _belt_stops(r, d, t)),
    FaultCase("enable-drop", "ENABLE dropped with the belt running: positions held", (),
              _set(HmiEnable=False), _set(HmiEnable=True), expect_state="HOLD", extra=_held),
)}


def fault_scenario(name: str) -> Callable[[PlcLibrary], ScenarioResult]:
    case = CASES[name]
    return lambda plc: play(plc, case)


def stall(plc: PlcLibrary) -> ScenarioResult:
    """A seized external piston in manual mode: the valve is driven without motion -> fault.

    The piston is commanded back (a retraction cannot build an over-force,
    which would trip first), so the stall monitor is what acts.

    Safe state: the external cylinder is locked and its valve centred; after
    the piston is freed and the fault acknowledged, manual mode moves it again.
    """
    rig = bench_rig(plc)
    rig.set_input("HmiManualMode", True)
    rig.set_input("HmiPosRefExt_mm", MANUAL_START_MM)
    rig.set_input("HmiPosRefInt_mm", MANUAL_START_MM)
    rig.run(MANUAL_PARK_S)
    _jam(rig)
    t_fault = rig.time_s
    rig.set_input("HmiPosRefExt_mm", MANUAL_START_MM - MANUAL_STEP_MM)
    rig.run(STALL_OBSERVE_S)
    during = rig.trace.window(t_fault)
    detected = _first(during.t_s, during["StateCode"] == STATE_CODES["FAULT"]) - t_fault
    after_trip = during.window(t_fault + detected + STALL_SETTLE_S)
    checks = [
        Check("detection_s", detected, STALL_DETECT_MAX_S, "<="),
        Check("detection_not_before_s", detected, STALL_DETECT_MIN_S, ">="),
        Check("fault_bit_stall_ext", float(has_fault(during["FaultWord"][-1], "STALL_EXT")), 0.5, ">"),
        Check("ext_lock_open", float(np.max(after_trip["LockOpenExt"])), 0.5, "<"),
        Check("ext_valve_pct", float(np.max(np.abs(after_trip["u.valve_ext_pct"]))), 0.0, "<="),
    ]
    _unjam(rig)
    rig.set_input("HmiPosRefExt_mm", MANUAL_START_MM)
    rig.run(1.0)
    acknowledge(rig)
    rig.run(RECOVER_S)
    recovered_at = rig.time_s
    rig.set_input("HmiPosRefExt_mm", MANUAL_START_MM + MANUAL_STEP_MM)
    rig.run(RECOVER_S)
    checks += [
        Check("state_after_ack", float(rig.trace.window(recovered_at)["StateCode"][0] == STATE_CODES["MANUAL"]),
              0.5, ">"),
        Check("moves_after_ack_mm", abs(rig.plant_value("pos_ext_mm") - (MANUAL_START_MM + MANUAL_STEP_MM)),
              MANUAL_TOLERANCE_MM, "<"),
    ]
    metrics = {"detection_s": detected, "fault_word": int(np.max(during["FaultWord"])),
               "position_after_ack_mm": rig.plant_value("pos_ext_mm")}
    return ScenarioResult("fault-stall", metrics, checks, rig.trace, PLOT_GROUPS)


def plc_halt(plc: PlcLibrary) -> ScenarioResult:
    """The PLC stops (or the fieldbus watchdog drops every output to 0 V) at 150 km/h.

    Nothing in the PLC can act then: what happens is the plant's answer to
    0 V everywhere. The valves centre, the drive loses its enable and
    brakes, and the lock valves, taken as normally closed, lock both
    cylinders: the tension stays. The same run without working locks (the
    lock outputs stuck energised) shows what the centred valves alone do.
    """
    metrics: dict = {}
    traces = {}
    for variant, locks_work in (("locked", True), ("unlocked", False)):
        rig = running_rig(plc, HALT_SPEED_KM_H, 30.0)
        t_halt = rig.time_s
        if not locks_work:
            rig.inject_fault("LockOpenExt", "stuck_raw", 1.0)
            rig.inject_fault("LockOpenInt", "stuck_raw", 1.0)
        rig.plc_halted = True
        rig.run(HALT_OBSERVE_S)
        trace = rig.trace.window(t_halt)
        traces[variant] = rig.trace
        for name, column in (("ext", "force_belt_ext_n"), ("int", "force_belt_int_n")):
            at = {t: float(trace[column][min(len(trace) - 1, int(round(t / rig.period_s)))]) / N_PER_KN
                  for t in HALT_SAMPLES_S}
            metrics[f"{variant}_force_{name}_kN"] = [at[t] for t in HALT_SAMPLES_S]
        metrics[f"{variant}_min_total_force_kN"] = float(np.min(trace["force_belt_ext_n"]
                                                               + trace["force_belt_int_n"])) / N_PER_KN
        metrics[f"{variant}_speed_km_h"] = [float(trace["belt_speed_km_h"][min(len(trace) - 1,
                                                                               int(round(t / rig.period_s)))])
                                            for t in HALT_SAMPLES_S]
        metrics[f"{variant}_max_lateral_excursion_mm"] = float(np.max(np.abs(trace["belt_lateral_mm"]
                                                                             - BELT_CENTRE_MM)))
    metrics["sample_times_s"] = list(HALT_SAMPLES_S)
    start_total = metrics["locked_force_ext_kN"][0] + metrics["locked_force_int_kN"][0]
    checks = [
        Check("locked_min_total_force_kN", metrics["locked_min_total_force_kN"], HALT_KEEP_FRACTION * start_total,
              ">"),
        Check("locked_max_lateral_excursion_mm", metrics["locked_max_lateral_excursion_mm"], WINDOW_MM, "<"),
        Check("drive_stopped_km_h", metrics["locked_speed_km_h"][-1], STOPPED_KM_H, "<"),
    ]
    return ScenarioResult("plc-halt", metrics, checks, traces["locked"], PLOT_GROUPS)


MANUAL_START_MM = 10.0
MANUAL_STEP_MM = 5.0
MANUAL_PARK_S = 1.5
MANUAL_TOLERANCE_MM = 0.05
STALL_OBSERVE_S = 3.0
STALL_SETTLE_S = 0.01
STALL_DETECT_MIN_S = 1.0  # FB_MotionMonitor: 1 s of command without 0.2 mm of travel
STALL_DETECT_MAX_S = 1.1
HALT_SAMPLES_S = (0.0, 1.0, 2.0, 5.0, 10.0)
HALT_KEEP_FRACTION = 0.9  # locked: the tension stays within 10 % for the 10 s
