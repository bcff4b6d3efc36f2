"""Drift characterization (brief 3.5, experiment 5.6): drift per roller turn
against an imposed misalignment, fitted from the micrometer signal.

The belt is tensioned by the PLC's sequence (brief 4.2), which stores the
minimum-tension positions; with the belt stopped it is released and taken
back to those positions in the application's manual mode, whose position
references impose each misalignment symmetrically: the external piston
at xi_min_ext + dxi/2, the internal at xi_min_int - dxi/2, so each belt
reaction moves by K dxi / 12 (4.6 kN per mm) around the preload. dxi is
what an experimenter reads on the transducers: the travel of each piston
from its force-balanced position, (xi_e - xi_min_e) - (xi_i - xi_min_i).

The application lets the belt turn only in TENSIONED, where the centring
acts and sets the misalignment itself; it has no mode that turns the belt
under fixed position references. So the rig holds the drive-enable
terminal on (DriveEnable held at raw 1 by `Rig.inject_fault`, and the drive's
speed-limit channel at its full scale) while the
operator's speed set point spins the belt at SPEED_RPM; everything else is
the PLC's (position loops, faults: the belt must stay inside the PLC's
+-5 mm lateral window, or it trips).

Each point: the belt is first walked to the side its drift will leave
from (a misalignment far from the brief's zero-drift 1.455 mm), the point's
misalignment imposed and settled, then the micrometer is recorded (as the
PLC reads it: ripple, noise and the 0.2 mm steps included) against the
roller's turns (the PLC's speed reading, integrated) until the belt has
walked WALK_MM or MAX_TURNS turns have passed. The slope per turn is
fitted with the ripple's first two harmonics alongside
(sil.plant.calibration.drift_slope_per_turn), then a straight line through
the points gives the slope [mm/turn per mm] and the zero-drift
misalignment. Bench (table of brief 3.6): 0.878 mm/turn per mm, zero drift
at 1.455 mm; checks: within 5 % and 0.15 mm.
"""
from __future__ import annotations

import math

import numpy as np

from sil.plant.calibration import BENCH_DRIFT, drift_slope_per_turn, fit_drift_line
from sil.plc import PlcLibrary
from sil.rig import Rig
from sil.scenarios.base import Check, ScenarioResult
from sil.scenarios.bench import (BELT_CENTRE_MM, BELT_LENGTH_M, ROLLER_DIAMETER_M, STATE_CODES, bench_rig,
                                 run_until_output, spin)
from sil.scenarios.operator import manual_to, release, require_tension
from sil.scenarios.protocol import N_PER_KN, Setting, stated, tensioned

MISALIGNMENTS_MM = (-2.0, -1.0, 0.0, 1.0, 2.0, 3.0)  # the bench's table spans -2.1..3.1 mm
SPEED_RPM = 60.0  # 11 km/h: one turn a second; a change of misalignment settles within a quarter turn
SPIN_UP_S = 5.0
BENCH_SLOPE = 0.878  # mm/turn per mm, straight-line fit of the bench's table (brief 3.5)
BENCH_ZERO_MM = 1.455
SLOPE_TOLERANCE = 0.05  # brief 3.5 acceptance: within 5 %
ZERO_TOLERANCE_MM = 0.15
TURNS_PER_REVOLUTION = BELT_LENGTH_M / (math.pi * ROLLER_DIAMETER_M)  # the ripple's period [turns]
WINDOW_MM = 3.5  # a record ends +-3.5 mm from centre: the next change of misalignment takes the
# belt up to a quarter turn further (0.8 mm at 3 mm/turn), and the PLC trips at 5 mm
WALK_MM = 6.0  # a point records until the belt has walked this far ...
MAX_TURNS = 8.0  # ... or this many roller turns (4.5 ripple periods)
REPOSITION_PLUS_MM, REPOSITION_MINUS_MM = 3.0, -0.5  # walk the belt outwards / inwards (+1.4, -1.7 mm/turn);
# 3 mm is as far as the edge stress allows: the tilt loads one edge to 416 MPa (440 MPa limit)
START_OFFSET_MM = 3.0  # a point with a known drift direction starts this far on the other side of centre
SIGN_BAND_MM = 0.5  # within this of the brief's zero-drift misalignment a point starts from centre
SETTLE_S = 0.3  # the loops settle on a new misalignment (a step of the manual references)
APPROACH_RATE_MM_S = 3.0  # the first approach to the tensioned positions (brief 4.2's approach speed)
POLL_SCANS = 10
TIMEOUT_S = 60.0
POINT_TIME_FACTOR = 4.0  # a point ends after 4 x the time MAX_TURNS take at SPEED_RPM
DRIVE_LIMIT_OPEN_RAW = 32767.0  # +10 V on the speed-limit channel: 1000 rpm, no limit


def drift_characterization(plc: PlcLibrary, misalignments_mm: tuple[float, ...] = MISALIGNMENTS_MM,
                           seed: int = 1) -> ScenarioResult:
    rig = bench_rig(plc, seed=seed)
    rig.run(0.5)
    require_tension(rig)
    xi_min = rig.output("XiMinExt_mm"), rig.output("XiMinInt_mm")
    forces = (rig.plant_value("force_belt_ext_n") / N_PER_KN, rig.plant_value("force_belt_int_n") / N_PER_KN)
    release(rig)
    _impose(rig, xi_min, BENCH_ZERO_MM, APPROACH_RATE_MM_S)
    start_s = rig.time_s
    rig.inject_fault("DriveEnable", "stuck_raw", 1.0)
    rig.inject_fault("DriveSpeedLimitRaw", "stuck_raw", DRIVE_LIMIT_OPEN_RAW)  # the PLC limits only a tensioned belt
    spin(rig, SPEED_RPM, SPIN_UP_S)
    points = [_measure_point(rig, xi_min, dxi) for dxi in misalignments_mm]
    _impose(rig, xi_min, BENCH_ZERO_MM)
    rig.set_plant_input("roller_speed_ref_rpm", 0.0)
    run_until_output(rig, "RollerSpeed_rpm", lambda v: abs(v) < 1.0, TIMEOUT_S)
    rig.inject_fault("DriveEnable", "none")
    rig.inject_fault("DriveSpeedLimitRaw", "none")
    rig.run(0.5)
    trace = rig.trace
    slope, zero = fit_drift_line([(p["misalignment_mm"], p["drift_mm_per_turn"]) for p in points])
    plant_slope, plant_zero = fit_drift_line([(p["plant_misalignment_mm"], p["drift_mm_per_turn"]) for p in points])
    bench_slope, bench_zero = fit_drift_line(BENCH_DRIFT)
    after = trace.window(start_s)
    metrics = {
        "slope_mm_per_turn_per_mm": slope,
        "zero_drift_misalignment_mm": zero,
        "bench_slope_mm_per_turn_per_mm": bench_slope,
        "bench_zero_drift_misalignment_mm": bench_zero,
        "slope_error_pct": 100.0 * (slope - BENCH_SLOPE) / BENCH_SLOPE,
        "zero_drift_error_mm": zero - BENCH_ZERO_MM,
        "slope_on_plant_misalignment_mm_per_turn_per_mm": plant_slope,
        "zero_drift_on_plant_misalignment_mm": plant_zero,
        "points": points,
        "bench_table": [{"misalignment_mm": d, "drift_mm_per_turn": v} for d, v in BENCH_DRIFT],
        "speed_rpm": SPEED_RPM,
        "xi_min_ext_mm": xi_min[0], "xi_min_int_mm": xi_min[1],
        "max_lateral_excursion_mm": float(np.max(np.abs(after["belt_lateral_mm"] - BELT_CENTRE_MM))),
        "fault_word": int(np.max(trace["FaultWord"])),
    }
    checks = [
        Check("slope_error", abs(slope - BENCH_SLOPE) / BENCH_SLOPE, SLOPE_TOLERANCE, "<="),
        Check("zero_drift_error_mm", zero - BENCH_ZERO_MM, ZERO_TOLERANCE_MM, "abs<"),
        Check("fault_word", float(metrics["fault_word"]), 0.0, "<="),
        Check("state_manual_while_turning", float(np.all(after["StateCode"] == STATE_CODES["MANUAL"])), 0.5, ">"),
    ]
    setting = Setting("brief 5.6", tensioned(*forces), "tensioned by the PLC's sequence, released, brought back "
                      "to the minimum-tension positions by manual references, misalignments imposed symmetrically",
                      seed)
    return stated(ScenarioResult("drift-characterization", metrics, checks, trace, PLOT_GROUPS), setting, start_s)


def _impose(rig: Rig, xi_min: tuple[float, float], dxi_mm: float, rate_mm_s: float = 0.0) -> None:
    """Manual references for a misalignment dxi [mm], half on each piston (steps unless a
    rate is given); settle."""
    manual_to(rig, xi_min[0] + 0.5 * dxi_mm, xi_min[1] - 0.5 * dxi_mm, rate_mm_s, TIMEOUT_S)
    rig.run(SETTLE_S)


def _lateral(rig: Rig) -> float:
    return rig.output("BeltLateral_mm")


def _walk_to(rig: Rig, xi_min: tuple[float, float], target_mm: float) -> None:
    """Walk the belt to target_mm (the PLC's reading) with a misalignment far from zero drift."""
    outwards = target_mm > _lateral(rig)
    _impose(rig, xi_min, REPOSITION_PLUS_MM if outwards else REPOSITION_MINUS_MM)
    deadline = rig.time_s + TIMEOUT_S
    while (_lateral(rig) < target_mm if outwards else _lateral(rig) > target_mm) and rig.time_s < deadline:
        rig.run_scans(POLL_SCANS)


def _measure_point(rig: Rig, xi_min: tuple[float, float], dxi_mm: float) -> dict:
    expected = dxi_mm - BENCH_ZERO_MM  # sign of the drift by the brief's law
    direction = 0.0 if abs(expected) < SIGN_BAND_MM else math.copysign(1.0, expected)
    _walk_to(rig, xi_min, BELT_CENTRE_MM - direction * START_OFFSET_MM)
    _impose(rig, xi_min, dxi_mm)
    start = rig.scan
    start_mm = _lateral(rig)
    turns = 0.0
    deadline = rig.time_s + POINT_TIME_FACTOR * MAX_TURNS * 60.0 / SPEED_RPM  # a belt that does not turn ends too
    while abs(_lateral(rig) - start_mm) < WALK_MM and turns < MAX_TURNS \
            and abs(_lateral(rig) - BELT_CENTRE_MM) < WINDOW_MM and rig.time_s < deadline:
        rig.run_scans(POLL_SCANS)
        turns += POLL_SCANS * rig.period_s * rig.output("RollerSpeed_rpm") / 60.0
    record = rig.trace.window(start * rig.period_s)
    turn_count = np.cumsum(record["RollerSpeed_rpm"]) * rig.period_s / 60.0
    drift = drift_slope_per_turn(turn_count, record["BeltLateral_mm"], TURNS_PER_REVOLUTION)
    measured = ((record["pos_ext_measured_mm"] - xi_min[0]) - (record["pos_int_measured_mm"] - xi_min[1]))
    return {
        "commanded_misalignment_mm": dxi_mm,
        "misalignment_mm": float(np.mean(measured)),
        "plant_misalignment_mm": float(np.mean(record["misalignment_mm"])),
        "drift_mm_per_turn": drift,
        "turns": float(turn_count[-1]),
        "walk_mm": float(record["BeltLateral_mm"][-1] - record["BeltLateral_mm"][0]),
        "force_ext_kN": float(np.mean(record["force_belt_ext_n"])) / N_PER_KN,
        "force_int_kN": float(np.mean(record["force_belt_int_n"])) / N_PER_KN,
    }


PLOT_GROUPS = [
    ("belt lateral: micrometer as the PLC reads it, and true [mm]", ["BeltLateral_mm", "belt_lateral_mm"]),
    ("misalignment [mm]", ["misalignment_mm"]),
    ("position [mm]", ["pos_ext_mm", "pos_int_mm", "RefExt_mm", "RefInt_mm"]),
    ("belt reaction [N]", ["force_belt_ext_n", "force_belt_int_n"]),
    ("roller speed [rpm]", ["roller_speed_rpm"]),
]
