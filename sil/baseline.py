"""The straightforward baseline: what an engineer would write first, on the same plant.

The plant's own equations (sil/plant/model.py: the two actuators' rates with
the belt's reaction, the pins of friction and end stops decided between
scans, the cavitation clamp, the slow part once per scan) integrated by
scipy's `solve_ivp` with its default settings (RK45, rtol 1e-3, atol 1e-6)
over each 1 ms scan; the controllers as plain Python difference equations
run once per scan: the two position loops of FB_PositionController
(Tustin, clamping anti-windup, +-30 % command limit) and the tensioning
procedure of brief 4.2 as FB_TensioningSequence runs it (ramps at 3 mm/s
towards 5 kN, then at 1 mm/s towards 40 kN, each scaled by the force
deficit). Commands reach the plant one scan later, as in the rig.

It is a yardstick, not a second rig: no I/O image, no sensor noise, the
controllers read the true positions and the thrusts from the true
pressures. The plant's rate function is the numba-compiled one, called
from Python at every right-hand-side evaluation, which is faster than a
plant rewritten in plain Python would be: the ratio measured against this
baseline is, if anything, an underestimate.

    result = run_baseline(PlantParams(), PositionLoopCoefficients(...), BaselineSettings(window_s=3.0))
    result.real_time_factor
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from sil.plant import PlantParams, build_plant
from sil.plant import model
from sil.plant.belt import belt_forces
from sil.plant.params import A_AREA_DW, A_AREA_UP, A_STROKE, A_VISC, P_ACT_EXT, P_ACT_INT, P_ATM_PA, P_CAV_PA
from sil.plant.piston import PIN_EXTENDED, PIN_FREE, PIN_RETRACTED, next_pin

MM_PER_M = 1e3
_ACTUATORS = ((model.X_EXT, P_ACT_EXT, model.X_PIN_EXT), (model.X_INT, P_ACT_INT, model.X_PIN_INT))
_FAST_STATES = 5  # per actuator: position, velocity, p_up, p_dw, spool


@dataclass(frozen=True)
class PositionLoopCoefficients:
    """The position controller's per-scan recursion (tools/design: ST_PositionControllerDesign)."""

    integrator_gain: float  # [%/mm] on E = e[k] + e[k-1]
    lag_pole: float  # [-]
    lag_gain: float  # [%/mm] on E


@dataclass(frozen=True)
class BaselineSettings:
    """What the baseline runs: the tensioning start of the bench scenarios (sil/scenarios/bench.py)."""

    window_s: float = 3.0  # simulated time from power-up
    period_s: float = 1e-3  # the PLC task
    start_at_s: float = 0.5  # START_STOP pressed (tensioning scenarios press it at 0.5 s)
    approach_speed_mm_s: float = 3.0  # brief 4.2
    contact_force_n: float = 5.0e3
    preload_speed_mm_s: float = 1.0
    preload_force_n: float = 40.0e3
    command_limit_pct: float = 30.0  # brief 4
    slowdown_fraction: float = 0.15  # FB_TensioningSequence: the ramp slows inside this share of the target
    slowdown_min_n: float = 2000.0
    tolerance_fraction: float = 0.02  # on target within this share of it
    tolerance_min_n: float = 250.0
    settle_time_s: float = 0.3  # both on target this long ends a step
    settle_filter_s: float = 0.2  # time constant of the settle decision's thrust filter


@dataclass
class BaselineResult:
    """Signals per scan (at the scan's start) and the cost of the run."""

    t_s: np.ndarray
    pos_ext_mm: np.ndarray
    pos_int_mm: np.ndarray
    thrust_ext_n: np.ndarray
    thrust_int_n: np.ndarray
    command_ext_pct: np.ndarray
    command_int_pct: np.ndarray
    wall_s: float
    rhs_evaluations: int

    @property
    def simulated_s(self) -> float:
        return float(len(self.t_s)) * (self.t_s[1] - self.t_s[0]) if len(self.t_s) > 1 else 0.0

    @property
    def real_time_factor(self) -> float:
        return self.simulated_s / self.wall_s if self.wall_s > 0 else math.inf


class PositionLoop:
    """FB_PositionController as a plain difference equation (float64)."""

    def __init__(self, c: PositionLoopCoefficients, limit_pct: float) -> None:
        self.c, self.limit = c, limit_pct
        self.integral = self.lag = self.previous = 0.0

    def step(self, reference_mm: float, position_mm: float) -> float:
        error = reference_mm - position_mm
        error_sum = error + self.previous
        self.previous = error
        self.lag = self.c.lag_pole * self.lag + self.c.lag_gain * error_sum
        integral_next = self.integral + self.c.integrator_gain * error_sum
        unlimited = integral_next + self.lag
        if unlimited > self.limit:
            if integral_next < self.integral:  # only out of the limit
                self.integral = integral_next
            return self.limit
        if unlimited < -self.limit:
            if integral_next > self.integral:
                self.integral = integral_next
            return -self.limit
        self.integral = integral_next
        return unlimited


class Tensioning:
    """The tensioning procedure of brief 4.2, as FB_TensioningSequence runs it (plain Python)."""

    APPROACH, PRELOAD, COMPLETE = "approach", "preload", "complete"

    def __init__(self, s: BaselineSettings, start_ext_mm: float, start_int_mm: float) -> None:
        self.s = s
        self.phase = self.APPROACH
        self.ref = [start_ext_mm, start_int_mm]
        self.smooth: list[float] | None = None
        self.settled_s = 0.0

    def step(self, forces_n: tuple[float, float]) -> list[float]:
        s = self.s
        if self.smooth is None:
            self.smooth = list(forces_n)
        alpha = s.period_s / (s.settle_filter_s + s.period_s)
        self.smooth = [f_s + alpha * (f - f_s) for f_s, f in zip(self.smooth, forces_n)]
        if self.phase == self.COMPLETE:
            return self.ref
        target, speed = ((s.contact_force_n, s.approach_speed_mm_s) if self.phase == self.APPROACH
                         else (s.preload_force_n, s.preload_speed_mm_s))
        slowdown = max(s.slowdown_fraction * target, s.slowdown_min_n)
        tolerance = max(s.tolerance_fraction * target, s.tolerance_min_n)
        holding = all(abs(target - f) <= tolerance for f in self.smooth)
        self.settled_s = self.settled_s + s.period_s if holding else 0.0
        if self.settled_s >= s.settle_time_s:
            self.settled_s = 0.0
            self.phase = self.PRELOAD if self.phase == self.APPROACH else self.COMPLETE
            return self.ref
        for side, force in enumerate(forces_n):
            self.ref[side] += speed * min(max((target - force) / slowdown, -1.0), 1.0) * s.period_s
        return self.ref


def run_baseline(params: PlantParams, coefficients: PositionLoopCoefficients,
                 settings: BaselineSettings | None = None) -> BaselineResult:
    """The tensioning start from power-up over settings.window_s, one solve_ivp per scan."""
    s = settings or BaselineSettings()
    plant = build_plant(params)
    p, x = plant.params.copy(), plant.x0.copy()
    u = plant.default_inputs()  # locks open (0), drive off, no tyre
    y = np.zeros(len(plant.outputs))
    loops = [PositionLoop(coefficients, s.command_limit_pct) for _ in range(2)]
    tensioning: Tensioning | None = None
    scans = int(round(s.window_s / s.period_s))
    start_scan = int(round(s.start_at_s / s.period_s))
    held = [0.0, 0.0]  # READY: the references held where the pistons were
    record = np.zeros((7, scans))
    evaluations = 0
    started = time.perf_counter()
    for k in range(scans):
        t = k * s.period_s
        model.output(x, u, p, t, y)
        positions = (y[model.Y_POS_EXT], y[model.Y_POS_INT])
        forces = (_gauge_thrust(p, x, P_ACT_EXT, model.X_EXT), _gauge_thrust(p, x, P_ACT_INT, model.X_INT))
        if k >= start_scan and tensioning is None:
            tensioning = Tensioning(s, *held)
            references = held  # the starting scan loads the start references
        elif tensioning is not None:
            references = tensioning.step(forces)
        else:
            references = held
        commands = [loop.step(ref, pos) for loop, ref, pos in zip(loops, references, positions)]
        record[:, k] = (t, *positions, *forces, *commands)
        evaluations += _advance(x, u, p, t, s.period_s)  # under the previous scan's commands
        u[model.U_VALVE_EXT], u[model.U_VALVE_INT] = commands
    wall = time.perf_counter() - started
    return BaselineResult(*record, wall_s=wall, rhs_evaluations=evaluations)


def _gauge_thrust(p: np.ndarray, x: np.ndarray, base: int, xb: int) -> float:
    """p_up S_up - p_dw S_dw [N] with gauge pressures (brief 4.2, as the PLC estimates it)."""
    atm = p[P_ATM_PA]
    return (x[xb + model.XA_PUP] - atm) * p[base + A_AREA_UP] - (x[xb + model.XA_PDW] - atm) * p[base + A_AREA_DW]


def _advance(x: np.ndarray, u: np.ndarray, p: np.ndarray, t: float, period_s: float) -> int:
    """One scan of the plant: solve_ivp over the fast part with the pins held, then the pins,
    the cavitation clamp and the slow part. Returns the right-hand-side evaluations."""
    pins = (x[model.X_PIN_EXT] != PIN_FREE, x[model.X_PIN_INT] != PIN_FREE)
    cmd_e, cmd_i = u[model.U_VALVE_EXT], u[model.U_VALVE_INT]
    lock_e, lock_i = u[model.U_LOCK_EXT], u[model.U_LOCK_INT]

    def rhs(_t: float, state: np.ndarray) -> np.ndarray:
        r_e, r_i = model.rates_with_spool(p, tuple(state[:_FAST_STATES]), tuple(state[_FAST_STATES:]), cmd_e,
                                          cmd_i, lock_e, lock_i, pins[0], pins[1])
        return np.array(r_e[:_FAST_STATES] + r_i[:_FAST_STATES])

    before = np.concatenate([x[xb:xb + _FAST_STATES] for xb, _, _ in _ACTUATORS])
    solution = solve_ivp(rhs, (t, t + period_s), before)
    after = solution.y[:, -1]
    f_e, f_i = belt_forces(p, after[0], after[_FAST_STATES])
    for (xb, base, pin_index), state, old, f_belt in zip(_ACTUATORS, (after[:5], after[5:]), (before[:5], before[5:]),
                                                      (f_e, f_i)):
        pos, vel, p_up, p_dw, spool = state
        active = p_up * p[base + A_AREA_UP] - p_dw * p[base + A_AREA_DW] - f_belt - p[base + A_VISC] * vel
        pin = next_pin(p, base, x[pin_index], pos, p[base + A_STROKE], vel, old[1], active)
        if pin != PIN_FREE:
            vel = 0.0
            pos = 0.0 if pin == PIN_RETRACTED else p[base + A_STROKE] if pin == PIN_EXTENDED else pos
        x[pin_index] = pin
        x[xb + model.XA_POS], x[xb + model.XA_VEL], x[xb + model.XA_SPOOL] = pos, vel, spool
        x[xb + model.XA_PUP], x[xb + model.XA_PDW] = max(p_up, p[P_CAV_PA]), max(p_dw, p[P_CAV_PA])
    x[model.X_FBELT_EXT], x[model.X_FBELT_INT] = belt_forces(p, x[model.X_EXT + model.XA_POS],
                                                             x[model.X_INT + model.XA_POS])
    model._slow_update(x, u, p, period_s)
    return int(solution.nfev)
