"""Open-loop experiments on the plant alone (no PLC), as the bench ran them
(brief 5.1 and 5.6), and the bench's calibration data (brief 3.6).

- `valve_velocity_table`: constant command, pistons free (belt slack),
  steady extension velocity per command, model beside bench.
- `drift_per_turn_mm`: the drift law's walk per roller turn.
- `drift_experiment` / `fit_drift_line`: pistons locked at a tensioned
  position with an imposed misalignment, belt spinning; drift per turn
  fitted from the simulated micrometer signal (ripple, noise and 0.2 mm
  resolution included), then the line through the points.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sil.plant.equilibrium import initial_state, tensioned_state
from sil.plant.model import (INPUTS, U_DRIVE_ENABLE, U_LOCK_EXT, U_LOCK_INT, U_SPEED_REF_RPM, U_VALVE_EXT,
                             U_VALVE_INT, X_DRV_REFERENCE, X_OMEGA, Y_ETA_MEAS, Y_POS_EXT, Y_POS_INT,
                             Y_SPEED_RPM, Y_THRUST_EXT, Y_THRUST_INT, default_inputs)
from sil.plant.params import (P_DRIFT_FRAME_MM, P_DRIFT_GAIN, P_DRIFT_ZERO_MM, PlantParams, drift_frame_offset_mm,
                              to_vector)
from sil.plant.sensors import seed_plant
from sil.plant.simulate import run_scans

SCAN_S = 1e-3
VOLT_TO_PCT = 10.0  # +-10 V = +-100 %

# brief 3.6: command [V], free extension velocity [mm/s] external, internal
BENCH_VELOCITIES = ((0.1, 0.0, 0.0), (0.3, 0.68, 0.22), (0.5, 3.28, 2.07), (1.0, 10.7, 9.19), (2.0, 24.1, 23.0))
FIT_ROWS_V = (0.5, 1.0)  # the rows the valve fit uses; the others are predictions
# brief 3.6: imposed misalignment [mm], drift per roller turn [mm]
BENCH_DRIFT = ((-2.11, -2.88), (-2.09, -3.59), (-1.09, -2.10), (-0.63, -1.91), (0.08, -0.91), (1.13, -0.30),
               (1.16, -0.13), (1.99, 0.29), (3.08, 1.37))

FREE_RUN_S = 10.0  # a constant-command run lasts 10 s ...
FREE_RUN_STOP_MM = 20.0  # ... or until the piston has travelled 20 mm (belt contact is at 29.5 / 33.4 mm)


@dataclass(frozen=True)
class FreeRun:
    """One constant-command run of a free piston."""

    t_s: np.ndarray
    pos_mm: np.ndarray
    thrust_n: np.ndarray  # p_up S_up - p_dw S_dw

    @property
    def mean_velocity_mm_s(self) -> float:
        """Travel over the whole run divided by its duration."""
        return float((self.pos_mm[-1] - self.pos_mm[0]) / (self.t_s[-1] - self.t_s[0]))

    @property
    def steady_thrust_n(self) -> float:
        """Mean pressure thrust over the second half: the bench's friction estimate (brief 5.1)."""
        return float(np.mean(self.thrust_n[self.t_s.size // 2:]))

    @property
    def steady_velocity_mm_s(self) -> float:
        """Slope of a line through the second half of the run (after the start transient)."""
        half = self.t_s.size // 2
        return float(np.polyfit(self.t_s[half:], self.pos_mm[half:], 1)[0])


def free_piston_run(params: PlantParams, which: str, command_pct: float, duration_s: float = FREE_RUN_S,
                    stop_mm: float = FREE_RUN_STOP_MM, p: np.ndarray | None = None) -> FreeRun:
    """Constant command on one valve from the retracted rest state; the other actuator is locked."""
    p = to_vector(params) if p is None else p
    x = initial_state(params, p)
    u = np.zeros(len(INPUTS))
    ext = which == "ext"
    u[U_VALVE_EXT if ext else U_VALVE_INT] = command_pct
    u[U_LOCK_INT if ext else U_LOCK_EXT] = 1.0
    record = np.array([Y_POS_EXT if ext else Y_POS_INT, Y_THRUST_EXT if ext else Y_THRUST_INT], dtype=np.int64)
    n = int(round(duration_s / SCAN_S))
    chunk = 250
    t, pos, thrust = [], [], []
    log = np.zeros((chunk, 2))
    done = 0
    while done < n:
        count = min(chunk, n - done)
        rows = run_scans(x, u, p, SCAN_S, count, done * SCAN_S, record, 1, log)
        t.append((done + np.arange(rows)) * SCAN_S)
        pos.append(log[:rows, 0].copy())
        thrust.append(log[:rows, 1].copy())
        done += count
        if pos[-1][-1] - pos[0][0] >= stop_mm:
            break
    t_all, pos_all, thrust_all = np.concatenate(t), np.concatenate(pos), np.concatenate(thrust)
    reached = np.nonzero(pos_all - pos_all[0] >= stop_mm)[0]
    if reached.size:
        end = reached[0] + 1
        t_all, pos_all, thrust_all = t_all[:end], pos_all[:end], thrust_all[:end]
    return FreeRun(t_all, pos_all, thrust_all)


def valve_velocity_table(params: PlantParams | None = None) -> list[dict]:
    """Steady free-extension velocity per command [mm/s], model and bench (brief 3.6)."""
    params = params or PlantParams()
    p = to_vector(params)
    rows = []
    for volts, ext_bench, int_bench in BENCH_VELOCITIES:
        ext_run = free_piston_run(params, "ext", volts * VOLT_TO_PCT, p=p)
        int_run = free_piston_run(params, "int", volts * VOLT_TO_PCT, p=p)
        rows.append({
            "command_v": volts,
            "ext_model": ext_run.steady_velocity_mm_s,
            "ext_bench": ext_bench,
            "int_model": int_run.steady_velocity_mm_s,
            "int_bench": int_bench,
            "ext_mean_10s": ext_run.mean_velocity_mm_s,
            "int_mean_10s": int_run.mean_velocity_mm_s,
            "ext_thrust_n": ext_run.steady_thrust_n,
            "int_thrust_n": int_run.steady_thrust_n,
            "fitted": volts in FIT_ROWS_V,
        })
    return rows


def format_velocity_table(rows: list[dict]) -> str:
    """The table as text: model, bench and error per row."""
    lines = [" U [V]   ext model  ext bench   err     int model  int bench   err",
             " -----   ---------  ---------  -----    ---------  ---------  -----"]
    for r in rows:
        def err(model: float, bench: float) -> str:
            return f"{100 * (model - bench) / bench:+5.1f}%" if bench else "  -   "
        tag = "  (fitted)" if r.get("fitted") else ""
        ext = f"{r['ext_model']:9.3f}  {r['ext_bench']:9.2f}  {err(r['ext_model'], r['ext_bench'])}"
        internal = f"{r['int_model']:9.3f}  {r['int_bench']:9.2f}  {err(r['int_model'], r['int_bench'])}"
        lines.append(f" {r['command_v']:4.1f}   {ext}   {internal}{tag}")
    return "\n".join(lines)


# ----------------------------------------------------------------------------- drift
def drift_per_turn_mm(misalignment_mm: float, roller_speed_rpm: float = 0.0,
                      params: PlantParams | None = None) -> float:
    """Belt walk per roller turn [mm] at a misalignment dxi [mm] in the plant's drift frame (brief 3.5).

    The law is proportional to speed, so per turn it does not depend on it;
    `roller_speed_rpm` only fixes the sign of a turn (reverse gear: negative).
    """
    p = to_vector(params or PlantParams())
    # dxi in the frame, so dxi - dxi_s is dxi + frame offset - zero point (belt.py)
    per_turn = p[P_DRIFT_GAIN] * (misalignment_mm + p[P_DRIFT_FRAME_MM] - p[P_DRIFT_ZERO_MM]) * 2.0 * math.pi
    return -per_turn if roller_speed_rpm < 0.0 else per_turn


def drift_rate_mm_s(misalignment_mm: float, roller_speed_rpm: float, params: PlantParams | None = None) -> float:
    """Belt lateral speed [mm/s] at a misalignment [mm] and roller speed [rpm]."""
    return drift_per_turn_mm(misalignment_mm, 1.0, params) * roller_speed_rpm / 60.0


@dataclass(frozen=True)
class DriftPoint:
    misalignment_mm: float  # imposed, in the plant's drift frame (its misalignment_mm output)
    drift_mm_per_turn: float  # fitted from the micrometer signal


TENSIONED_TRAVEL_MM = 1.95  # mean travel past contact: about 40 kN per actuator with the default belt


def drift_experiment(params: PlantParams, misalignments_mm: tuple[float, ...], speed_rpm: float = 200.0,
                     belt_revolutions: int = 2, seed: int = 1) -> list[DriftPoint]:
    """Brief 5.6 on the plant alone: for each misalignment, lock both pistons at a
    tensioned position that imposes it, spin the belt at `speed_rpm`, record the
    micrometer over whole belt revolutions and fit its slope per roller turn."""
    p = to_vector(params)
    seed_plant(seed)
    points = []
    record = np.array([Y_ETA_MEAS, Y_SPEED_RPM], dtype=np.int64)
    turns_per_revolution = params.belt.length_m / (2.0 * math.pi * params.belt.roller_radius_m)
    duration_s = belt_revolutions * turns_per_revolution * 60.0 / speed_rpm
    n = int(round(duration_s / SCAN_S))
    belt = params.belt
    # dxi is imposed in the plant's drift frame: the tilt past the contact positions that gives it
    frame_tilt_mm = drift_frame_offset_mm(belt) - (belt.contact_ext_mm - belt.contact_int_mm)
    for dxi in misalignments_mm:
        pos_e = belt.contact_ext_mm + TENSIONED_TRAVEL_MM + 0.5 * (dxi + frame_tilt_mm)
        pos_i = belt.contact_int_mm + TENSIONED_TRAVEL_MM - 0.5 * (dxi + frame_tilt_mm)
        x, _ = tensioned_state(params, pos_e, pos_i, p)
        x[X_OMEGA] = x[X_DRV_REFERENCE] = speed_rpm * 2.0 * math.pi / 60.0  # already at speed
        u = default_inputs()
        u[U_LOCK_EXT] = u[U_LOCK_INT] = 1.0
        u[U_DRIVE_ENABLE] = 1.0
        u[U_SPEED_REF_RPM] = speed_rpm
        log = np.zeros((n, record.size))
        run_scans(x, u, p, SCAN_S, n, 0.0, record, 1, log)
        turns = np.cumsum(log[:, 1]) * SCAN_S / 60.0
        points.append(DriftPoint(dxi, drift_slope_per_turn(turns, log[:, 0], turns_per_revolution)))
    return points


def drift_slope_per_turn(turns: np.ndarray, reading_mm: np.ndarray, turns_per_revolution: float) -> float:
    """Slope [mm/turn] of a micrometer record against roller turns, with the ripple's
    first two harmonics (once per belt revolution) fitted alongside: a plain line
    through a sine is biased even over whole periods."""
    phase = 2.0 * math.pi * turns / turns_per_revolution
    basis = np.column_stack([np.ones_like(turns), turns, np.sin(phase), np.cos(phase),
                             np.sin(2.0 * phase), np.cos(2.0 * phase)])
    coefficients = np.linalg.lstsq(basis, reading_mm, rcond=None)[0]
    return float(coefficients[1])


def fit_drift_line(points: list[DriftPoint] | tuple[tuple[float, float], ...]) -> tuple[float, float]:
    """(slope [mm/turn per mm], zero-drift misalignment [mm]) of a straight-line fit."""
    pairs = [(pt.misalignment_mm, pt.drift_mm_per_turn) if isinstance(pt, DriftPoint) else pt for pt in points]
    dxi, drift = np.array(pairs).T
    slope, intercept = np.polyfit(dxi, drift, 1)
    return float(slope), float(-intercept / slope)
