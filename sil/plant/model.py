"""The belt-control plant assembled: state layout, the RK4 step, the outputs.

Per 1 ms scan, `step`
  1. integrates the fast part (two valves, four chambers, two pistons
     coupled through the belt's reaction) with classical RK4: at least
     `substeps` steps, more when a stiffness bound asks for them (a wide
     open valve feeding a small chamber, see params._orifice_stiffness_*);
     between RK4 steps it clamps cavitating chambers and decides the pins
     (friction sticking, end stops: sil/plant/piston.py);
  2. advances the slow part once (drive, belt travel, lateral drift and
     slip) and caches what the outputs need (tyre forces, grips, ripple);
  3. draws the sensor noise that the next outputs will show.
`output` only reads the state: calling it twice gives the same values.

State (SI inside; index constants X_*): per actuator position [m],
velocity [m/s], p_up, p_dw [Pa absolute], spool [% of command], the
volumes that have flowed into each chamber [m^3]; then the pins,
cavitation flags and count, drive, belt, cached values, noise samples and
the RK4 step's scratch (the valves' openings at its stages, its first
stage's rates).
"""
from __future__ import annotations

import math

import numpy as np

from numba import carray, cfunc, njit

from sil.plant.belt import (belt_forces, belt_stress_mpa, drift_rate_mm_s, edge_stretch_min_mm, lateral_grip_n,
                            lateral_slip_mm_s, misalignment_mm)
from sil.plant.chamber import pressure_rate
from sil.plant.drive import RPM_PER_RAD_S, drive_update
from sil.plant.interface import OUTPUT_SIGNATURE, STEP_SIGNATURE
from sil.plant.params import (A_AREA_DW, A_AREA_UP, A_ATM_FORCE, A_INV_MASS, A_OFFSET, A_STROKE, A_V_DW_FULL,
                              A_VDEAD_UP, A_VISC, P_ACT_EXT, P_ACT_INT, P_ATM_PA, P_BELT_LENGTH, P_BRAKE_GRIP_DRY,
                              P_BRAKE_GRIP_WET, P_CAV_PA, P_ETA_CENTRE_MM, P_ETA_RUNOFF_MM, P_MECH_OMEGA_MAX,
                              P_ORIFICE_STIFFNESS, P_PULL_GRIP_DRY, P_PULL_GRIP_WET, P_QTAB_MAX_RATIO, P_ROLLER_R,
                              P_SUBSTEPS, STABLE_STEP)
from sil.plant.piston import (PIN_EXTENDED, PIN_FREE, PIN_RETRACTED, event_fraction, friction_force, next_pin,
                              pin_at_event)
from sil.plant.sensors import (NOISE_MICROMETER, NOISE_P_DW_EXT, NOISE_P_DW_INT, NOISE_P_UP_EXT,
                               NOISE_P_UP_INT, NOISE_POS_EXT, NOISE_POS_INT, NOISE_BLOCK, NOISE_SPEED,
                               draw_noise, measured_lateral_mm, measured_position_mm, measured_pressure_bar,
                               measured_speed_rpm, pressure_bias_bar, ripple_mm)
from sil.plant.tyre import tyre_forces
from sil.plant.valve import opening_flows, spool_rate, valve_opening

# ----------------------------------------------------------------------------- inputs
INPUTS = (
    "valve_ext_pct", "valve_int_pct", "lock_ext", "lock_int", "drive_enable", "roller_speed_ref_rpm",
    "tyre_fz_n", "tyre_slip_angle_deg", "tyre_mu_x", "tyre_mu_y",
    "contact_wet",  # 1.0: wet belt-roller contact (belt.friction_wet), 0.0: dry
    "drive_speed_limit_rpm",  # the drive's speed limit input: it takes the smaller of this and the set-point
)
(U_VALVE_EXT, U_VALVE_INT, U_LOCK_EXT, U_LOCK_INT, U_DRIVE_ENABLE, U_SPEED_REF_RPM,
 U_TYRE_FZ, U_TYRE_SLIP_DEG, U_TYRE_MU_X, U_TYRE_MU_Y, U_CONTACT_WET, U_DRIVE_LIMIT_RPM) = range(len(INPUTS))
DRIVE_UNLIMITED_RPM = 1.0e4  # the limit input's value when nothing drives it: far above the drive's reach


def default_inputs() -> np.ndarray:
    """Plant inputs at rest: valves centred, locks open, drive off, no tyre, the speed limit open."""
    u = np.zeros(len(INPUTS))
    u[U_DRIVE_LIMIT_RPM] = DRIVE_UNLIMITED_RPM
    return u

# ----------------------------------------------------------------------------- state
XA_POS, XA_VEL, XA_PUP, XA_PDW, XA_SPOOL, XA_VOL_UP, XA_VOL_DW = range(7)
XA_BLOCK = 7
X_EXT = 0
X_INT = XA_BLOCK
X_PIN_EXT = 2 * XA_BLOCK  # piston.PIN_*: free, stuck, at a stop
X_PIN_INT = X_PIN_EXT + 1
X_CAV_FLAGS = X_PIN_INT + 1  # four flags: up/dw ext, up/dw int at the cavitation clamp
X_CAV_COUNT = X_CAV_FLAGS + 4  # times a chamber reached the clamp
X_OMEGA = X_CAV_COUNT + 1  # roller speed [rad/s]
X_DRV_INTEGRAL = X_OMEGA + 1  # speed loop integrator [N m]
X_DRV_REFERENCE = X_DRV_INTEGRAL + 1  # ramped speed reference [rad/s]
X_DRV_TORQUE = X_DRV_REFERENCE + 1  # last drive torque [N m]
X_ETA = X_DRV_TORQUE + 1  # belt lateral position [mm]
X_BELT_TRAVEL = X_ETA + 1  # belt travel modulo its length [m] (phase of the ripple)
X_SLIP = X_BELT_TRAVEL + 1  # last lateral slip speed [mm/s]
X_TYRE_LONG = X_SLIP + 1  # cached per scan: tyre force along the belt [N]
X_TYRE_LAT = X_TYRE_LONG + 1  # across the belt [N]
X_LAT_GRIP = X_TYRE_LAT + 1  # lateral grip [N]
X_LONG_GRIP_RATIO = X_LAT_GRIP + 1  # |F_xi| / longitudinal grip
X_RIPPLE = X_LONG_GRIP_RATIO + 1  # micrometer ripple [mm]
X_SUBSTEPS_USED = X_RIPPLE + 1  # RK4 steps of the last scan
X_SLIP_ANGLE_DEG = X_SUBSTEPS_USED + 1  # the slip angle whose sine and cosine are cached
X_SIN_SLIP = X_SLIP_ANGLE_DEG + 1
X_COS_SLIP = X_SIN_SLIP + 1
X_FBELT_EXT = X_COS_SLIP + 1  # belt reaction at the end of the last RK4 step [N]
X_FBELT_INT = X_FBELT_EXT + 1
X_NOISE = X_FBELT_INT + 1  # the noise block: this scan's unit-variance samples, the stream's key and count
# Scratch of the RK4 step, in the state because step allocates nothing, and because values the
# stage loop reads from memory cost less than values it carries through its four iterations:
OPENING_SLOTS = 5  # one valve opening (valve.valve_opening)
X_OPENINGS = X_NOISE + NOISE_BLOCK  # per actuator (ext, int) the valve's opening at each RK4 stage
RATE_SLOTS = 6  # the rates of one actuator (_actuator_rates)
X_STAGE1 = X_OPENINGS + 2 * 4 * OPENING_SLOTS  # the first stage's rates (ext, int): the event split's interpolation
N_STATE = X_STAGE1 + 2 * RATE_SLOTS

# ----------------------------------------------------------------------------- outputs
OUTPUTS = (
    "pos_ext_mm", "pos_int_mm", "vel_ext_mm_s", "vel_int_mm_s",
    "p_up_ext_bar", "p_dw_ext_bar", "p_up_int_bar", "p_dw_int_bar",  # gauge
    "force_belt_ext_n", "force_belt_int_n",
    "belt_lateral_mm", "belt_lateral_measured_mm",
    "roller_speed_rpm", "belt_speed_km_h", "misalignment_mm", "cavitation_count",
    # sensor readings (engineering units) for the I/O definition to bind
    "pos_ext_measured_mm", "pos_int_measured_mm",
    "p_up_ext_measured_bar", "p_dw_ext_measured_bar", "p_up_int_measured_bar", "p_dw_int_measured_bar",
    "roller_speed_measured_rpm",
    # further true quantities
    "thrust_ext_n", "thrust_int_n",  # p_up S_up - p_dw S_dw
    "spool_ext_pct", "spool_int_pct",  # lagged valve commands
    "drive_torque_n_m",
    "tyre_force_long_n", "tyre_force_lat_n",
    "lateral_grip_n", "lateral_slip_mm_s", "longitudinal_grip_ratio",
    "belt_run_off",  # 1.0 when the belt sits at its run-off limit
    "belt_stress_mpa",  # bending + centrifugal + tight side at the more stretched edge (limit 440 MPa, brief 2)
    "belt_edge_stretch_min_mm",  # the less stretched belt edge's travel past contact: <= 0 when that edge is slack
    "pin_ext", "pin_int",  # 0 free, 1 stuck by friction, 2 at the retracted stop, 3 at the extended stop
    "volume_in_up_ext_cm3", "volume_in_dw_ext_cm3", "volume_in_up_int_cm3", "volume_in_dw_int_cm3",
    "substeps",  # RK4 steps taken in the last scan
)
(Y_POS_EXT, Y_POS_INT, Y_VEL_EXT, Y_VEL_INT, Y_PUP_EXT, Y_PDW_EXT, Y_PUP_INT, Y_PDW_INT,
 Y_FBELT_EXT, Y_FBELT_INT, Y_ETA, Y_ETA_MEAS, Y_SPEED_RPM, Y_BELT_KMH, Y_MISALIGN, Y_CAV_COUNT,
 Y_POS_EXT_MEAS, Y_POS_INT_MEAS, Y_PUP_EXT_MEAS, Y_PDW_EXT_MEAS, Y_PUP_INT_MEAS, Y_PDW_INT_MEAS,
 Y_SPEED_MEAS, Y_THRUST_EXT, Y_THRUST_INT, Y_SPOOL_EXT, Y_SPOOL_INT, Y_DRIVE_TORQUE,
 Y_TYRE_LONG, Y_TYRE_LAT, Y_LAT_GRIP, Y_LAT_SLIP, Y_LONG_GRIP_RATIO, Y_RUN_OFF, Y_BELT_STRESS, Y_EDGE_STRETCH,
 Y_PIN_EXT, Y_PIN_INT, Y_VOL_UP_EXT, Y_VOL_DW_EXT, Y_VOL_UP_INT, Y_VOL_DW_INT, Y_SUBSTEPS) = range(len(OUTPUTS))

# LLVM's value-safe fast-math subset for step (fused multiply-add, reciprocals): no nnan/ninf, so
# NaN and inf keep their IEEE meaning. No reassoc: how LLVM reassociates depends on the code around,
# and the rig's C entry and a direct call must compute the same plant to the bit. output() has none:
# it is inlined into its callers, where even the choice of fused multiply-adds would vary.
HOT_MATH = {"contract", "arcp", "nsz"}
_BAR_PER_PA = 1.0e-5
_KM_H_PER_M_S = 3.6
_MAX_SUBSTEPS = 64  # a bound on the adaptive count (reached only by absurd parameter sets)
NO_GRIP_RATIO = 1.0e6  # longitudinal_grip_ratio reported when a tyre force meets a slack belt


# ----------------------------------------------------------------------------- fast part
@njit(cache=True, inline="always")
def _actuator_rates(p, base, pos, vel, p_up, p_dw, opening, f_belt, pinned):
    """Rates of (pos, vel, p_up, p_dw) and the port flows (Q_up, Q_dw) of one actuator
    whose valve stands at `opening` (valve.valve_opening)."""
    q_up, q_dw = opening_flows(p, opening, p_up, p_dw)
    area_up = p[base + A_AREA_UP]
    area_dw = p[base + A_AREA_DW]
    if pinned:
        vel = 0.0
        d_vel = 0.0
    else:
        active = _active(p, base, (pos, vel, p_up, p_dw), f_belt)
        d_vel = (active - friction_force(p, base, vel, active)) * p[base + A_INV_MASS]
    v_up = p[base + A_VDEAD_UP] + area_up * pos
    v_dw = p[base + A_V_DW_FULL] - area_dw * pos
    # one division for both chambers, early: it would otherwise end each rate's dependency chain
    inv_both = 1.0 / (v_up * v_dw)
    d_up = pressure_rate(p, p_up, v_dw * inv_both, q_up - area_up * vel)
    d_dw = pressure_rate(p, p_dw, v_up * inv_both, q_dw + area_dw * vel)
    return vel, d_vel, d_up, d_dw, q_up, q_dw


@njit(cache=True, inline="always")
def _rates(p, e, i, opening_e, opening_i, pinned_e, pinned_i):
    f_e, f_i = belt_forces(p, e[0], i[0])
    r_e = _actuator_rates(p, P_ACT_EXT, e[0], e[1], e[2], e[3], opening_e, f_e, pinned_e)
    r_i = _actuator_rates(p, P_ACT_INT, i[0], i[1], i[2], i[3], opening_i, f_i, pinned_i)
    return r_e, r_i


@njit(cache=True)
def rates_with_spool(p, e, i, cmd_e, cmd_i, lock_e, lock_i, pinned_e, pinned_i):
    """The fast part's rates with the spools as states, (pos, vel, p_up, p_dw, spool) per
    actuator, for integrators other than `step`'s (which computes the spools' RK4 stages
    ahead of each step: `_valve_span`)."""
    r_e, r_i = _rates(p, e, i, valve_opening(p, P_ACT_EXT, e[4], lock_e), valve_opening(p, P_ACT_INT, i[4], lock_i),
                      pinned_e, pinned_i)
    return ((r_e[0], r_e[1], r_e[2], r_e[3], spool_rate(p, e[4], cmd_e)),
            (r_i[0], r_i[1], r_i[2], r_i[3], spool_rate(p, i[4], cmd_i)))


@njit(cache=True, inline="always")
def _stage(s, k, c):
    return s[0] + c * k[0], s[1] + c * k[1], s[2] + c * k[2], s[3] + c * k[3]


@njit(cache=True, inline="always")
def _load(x, base):
    return x[base + XA_POS], x[base + XA_VEL], x[base + XA_PUP], x[base + XA_PDW]


@njit(cache=True, inline="always")
def _accumulate(acc, k, weight):
    return (acc[0] + weight * k[0], acc[1] + weight * k[1], acc[2] + weight * k[2], acc[3] + weight * k[3],
            acc[4] + weight * k[4], acc[5] + weight * k[5])


@njit(cache=True, inline="always")
def _combine(s, acc, w):
    """The RK4 result: state s advanced by w times the weighted rate sum; the flows' volumes."""
    return s[0] + w * acc[0], s[1] + w * acc[1], s[2] + w * acc[2], s[3] + w * acc[3], w * acc[4], w * acc[5]


@njit(cache=True, inline="always")
def _spool_rk4(p, spool_pct, command_pct, h):
    """RK4 of the spool's lag over a step of h: its four stage values, the weighted sum of
    its stage rates with the first and last (for `_spool_at`), and the spool at the end. The
    spool's rate depends on the spool alone, so all of it is known before the step."""
    k1 = spool_rate(p, spool_pct, command_pct)
    s2 = spool_pct + 0.5 * h * k1
    k2 = spool_rate(p, s2, command_pct)
    s3 = spool_pct + 0.5 * h * k2
    k3 = spool_rate(p, s3, command_pct)
    s4 = spool_pct + h * k3
    k4 = spool_rate(p, s4, command_pct)
    acc = k1 + 2.0 * k2 + 2.0 * k3 + k4
    return (spool_pct, s2, s3, s4), (acc, k1, k4), spool_pct + h / 6.0 * acc


@njit(cache=True, inline="always")
def _valve_span(p, x, slot, base, spool_pct, command_pct, lock, h):
    """The valve over one RK4 step of h: writes its opening at each of the four stages to
    x[slot:] and returns the spool at the end. Known before the step (`_spool_rk4`), the
    openings stay off the integration's dependency chains."""
    stages, _, spool_end = _spool_rk4(p, spool_pct, command_pct, h)
    for k in range(4):
        _keep(x, slot + k * OPENING_SLOTS, valve_opening(p, base, stages[k], lock))
    return spool_end


@njit(cache=True, inline="always")
def _spool_at(p, spool_pct, command_pct, h, theta):
    """The spool at the fraction theta of an RK4 step of h (the continuous extension)."""
    _, (acc, k1, k4), _ = _spool_rk4(p, spool_pct, command_pct, h)
    b1, b23, b4 = _dense_weights(h, theta)
    return spool_pct + (b1 * k1 + b23 * (acc - k1 - k4) + b4 * k4)


@njit(cache=True, inline="always")
def _keep(x, slot, values):
    for k in range(len(values)):
        x[slot + k] = values[k]


@njit(cache=True, inline="always")
def _opening(x, slot):
    return x[slot], x[slot + 1], x[slot + 2], x[slot + 3], x[slot + 4]


@njit(cache=True, inline="always")
def _rates_kept(x, slot):
    return x[slot], x[slot + 1], x[slot + 2], x[slot + 3], x[slot + 4], x[slot + 5]


@njit(cache=True, inline="always")
def _clamp_cavitation(p, pressure, flag, count):
    """(pressure, flag, count) after the cavitation clamp; each new arrival at it counts."""
    if pressure <= p[P_CAV_PA]:
        if flag == 0.0:
            count += 1.0
        return p[P_CAV_PA], 1.0, count
    if pressure > 1.001 * p[P_CAV_PA]:
        flag = 0.0
    return pressure, flag, count


@njit(cache=True, inline="always")
def _rk4(x, p, e, i, h, pinned_e, pinned_i):
    """One classical RK4 step of both actuators from (e, i) with the valves' openings that
    `_valve_span` left in x: their new 4-states plus the volumes that flowed into each
    chamber during it, and per actuator the weighted rate sum with the last stage's rates
    (with the first stage's, kept in x, what `_dense` needs). The four stages run as a loop
    around one call of the rates, so the model is inlined once, not four times."""
    acc_e = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    acc_i = acc_e
    k_e, k_i = acc_e, acc_e
    se, si = e, i
    for stage in range(4):
        slot = X_OPENINGS + stage * OPENING_SLOTS
        k_e, k_i = _rates(p, se, si, _opening(x, slot), _opening(x, slot + 4 * OPENING_SLOTS), pinned_e, pinned_i)
        if stage == 0:
            _keep(x, X_STAGE1, k_e)
            _keep(x, X_STAGE1 + RATE_SLOTS, k_i)
        weight = 1.0 if stage == 0 or stage == 3 else 2.0
        acc_e = _accumulate(acc_e, k_e, weight)
        acc_i = _accumulate(acc_i, k_i, weight)
        advance = h if stage == 2 else 0.5 * h  # the next stage's point (unused after the last)
        se = _stage(e, k_e, advance)
        si = _stage(i, k_i, advance)
    return _combine(e, acc_e, h / 6.0), _combine(i, acc_i, h / 6.0), (acc_e, k_e), (acc_i, k_i)


@njit(cache=True, inline="always")
def _dense(s, stages, k1, h, theta):
    """The RK4 step from s at the fraction theta of its length h (its continuous extension
    of order 3, from the stage rates: k1 and k4, and k2 + k3 out of the weighted sum);
    returns a step result as `_combine` does (4-state and the volumes flowed so far)."""
    acc, k4 = stages
    b1, b23, b4 = _dense_weights(h, theta)
    d = (b1 * k1[0] + b23 * (acc[0] - k1[0] - k4[0]) + b4 * k4[0],
         b1 * k1[1] + b23 * (acc[1] - k1[1] - k4[1]) + b4 * k4[1],
         b1 * k1[2] + b23 * (acc[2] - k1[2] - k4[2]) + b4 * k4[2],
         b1 * k1[3] + b23 * (acc[3] - k1[3] - k4[3]) + b4 * k4[3],
         b1 * k1[4] + b23 * (acc[4] - k1[4] - k4[4]) + b4 * k4[4],
         b1 * k1[5] + b23 * (acc[5] - k1[5] - k4[5]) + b4 * k4[5])
    return s[0] + d[0], s[1] + d[1], s[2] + d[2], s[3] + d[3], d[4], d[5]


@njit(cache=True, inline="always")
def _dense_weights(h, theta):
    """Weights of k1, of k2 and k3 (halved: k2 + k3 = acc - k1 - k4 over 2) and of k4 in
    RK4's continuous extension at the fraction theta of a step of h."""
    t2 = theta * theta
    t3 = t2 * theta
    return (h * (theta - 1.5 * t2 + t3 * (2.0 / 3.0)), h * 0.5 * (t2 - t3 * (2.0 / 3.0)),
            h * (t3 * (2.0 / 3.0) - 0.5 * t2))


@njit(cache=True, inline="always")
def _active(p, base, s, f_belt):
    """Net force on a piston in state s = (pos, vel, p_up, p_dw) before friction [N]: the
    pressures (absolute: the atmosphere pushes back on the rod's cross-section), the belt,
    the viscous damping."""
    return (s[2] * p[base + A_AREA_UP] - s[3] * p[base + A_AREA_DW] - p[base + A_ATM_FORCE] - f_belt
            - p[base + A_VISC] * s[1])


@njit(cache=True, inline="always")
def _store(x, p, xb, base, pin_index, flag_index, new, spool, pin):
    """Write one actuator's step result: pin constraint, cavitation clamp, volumes, spool."""
    pos, vel, p_up, p_dw = new[0], new[1], new[2], new[3]
    if pin != PIN_FREE:
        vel = 0.0
        if pin == PIN_RETRACTED:
            pos = 0.0
        elif pin == PIN_EXTENDED:
            pos = p[base + A_STROKE]
    count = x[X_CAV_COUNT]
    p_up, x[flag_index], count = _clamp_cavitation(p, p_up, x[flag_index], count)
    p_dw, x[flag_index + 1], count = _clamp_cavitation(p, p_dw, x[flag_index + 1], count)
    x[X_CAV_COUNT] = count
    x[pin_index] = pin
    x[xb + XA_POS] = pos
    x[xb + XA_VEL] = vel
    x[xb + XA_PUP] = p_up
    x[xb + XA_PDW] = p_dw
    x[xb + XA_SPOOL] = spool
    x[xb + XA_VOL_UP] += new[4]
    x[xb + XA_VOL_DW] += new[5]


@njit(cache=True, fastmath=HOT_MATH, inline="always")
def _substep(x, p, h, cmd_e, cmd_i, lock_e, lock_i):
    """One RK4 step of the fast part with its pins (friction, stops) and cavitation.

    When a pin changes within the step (piston released, stopping, reaching a
    stop) the step is split at the event time interpolated between its ends,
    so that the event's timing error is O(h^2), not O(h): the state at the
    event comes from the step's continuous extension (no new evaluations),
    the pin switches there, and the rest of the step is integrated anew. Both
    RK4 steps run through one call site (a short loop), so the model is
    compiled once."""
    pin_e, pin_i = x[X_PIN_EXT], x[X_PIN_INT]
    e = _load(x, X_EXT)
    i = _load(x, X_INT)
    spool_e, spool_i = x[X_EXT + XA_SPOOL], x[X_INT + XA_SPOOL]
    fe0, fi0 = x[X_FBELT_EXT], x[X_FBELT_INT]
    stroke_e, stroke_i = p[P_ACT_EXT + A_STROKE], p[P_ACT_INT + A_STROKE]
    after_event = False
    span = h
    while True:
        end_e = _valve_span(p, x, X_OPENINGS, P_ACT_EXT, spool_e, cmd_e, lock_e, span)
        end_i = _valve_span(p, x, X_OPENINGS + 4 * OPENING_SLOTS, P_ACT_INT, spool_i, cmd_i, lock_i, span)
        new_e, new_i, stages_e, stages_i = _rk4(x, p, e, i, span, pin_e != PIN_FREE, pin_i != PIN_FREE)
        f_e, f_i = belt_forces(p, new_e[0], new_i[0])
        if after_event:
            break
        theta_e, event_e = event_fraction(p, P_ACT_EXT, pin_e, stroke_e, e[0], e[1], _active(p, P_ACT_EXT, e, fe0),
                                          new_e[0], new_e[1], _active(p, P_ACT_EXT, new_e, f_e))
        theta_i, event_i = event_fraction(p, P_ACT_INT, pin_i, stroke_i, i[0], i[1], _active(p, P_ACT_INT, i, fi0),
                                          new_i[0], new_i[1], _active(p, P_ACT_INT, new_i, f_i))
        theta = min(theta_e, theta_i)
        if theta >= 1.0:
            break
        # at the event: switch the pin that changes there, store, integrate the rest
        at_e = _dense(e, stages_e, _rates_kept(x, X_STAGE1), h, theta)
        at_i = _dense(i, stages_i, _rates_kept(x, X_STAGE1 + RATE_SLOTS), h, theta)
        spool_e = _spool_at(p, spool_e, cmd_e, h, theta)
        spool_i = _spool_at(p, spool_i, cmd_i, h, theta)
        f_e, f_i = belt_forces(p, at_e[0], at_i[0])
        if theta_e == theta:
            pin_e = pin_at_event(p, P_ACT_EXT, event_e, _active(p, P_ACT_EXT, at_e, f_e))
        if theta_i == theta:
            pin_i = pin_at_event(p, P_ACT_INT, event_i, _active(p, P_ACT_INT, at_i, f_i))
        _store(x, p, X_EXT, P_ACT_EXT, X_PIN_EXT, X_CAV_FLAGS, at_e, spool_e, pin_e)
        _store(x, p, X_INT, P_ACT_INT, X_PIN_INT, X_CAV_FLAGS + 2, at_i, spool_i, pin_i)
        e = _load(x, X_EXT)
        i = _load(x, X_INT)
        after_event, span = True, (1.0 - theta) * h
    # the pins at the end of the step (an event missed by the split is caught here)
    pin_e = next_pin(p, P_ACT_EXT, pin_e, new_e[0], stroke_e, new_e[1], e[1], _active(p, P_ACT_EXT, new_e, f_e))
    pin_i = next_pin(p, P_ACT_INT, pin_i, new_i[0], stroke_i, new_i[1], i[1], _active(p, P_ACT_INT, new_i, f_i))
    _store(x, p, X_EXT, P_ACT_EXT, X_PIN_EXT, X_CAV_FLAGS, new_e, end_e, pin_e)
    _store(x, p, X_INT, P_ACT_INT, X_PIN_INT, X_CAV_FLAGS + 2, new_i, end_i, pin_i)
    if pin_e >= PIN_RETRACTED or pin_i >= PIN_RETRACTED:  # a stop may have moved a position
        f_e, f_i = belt_forces(p, x[X_EXT + XA_POS], x[X_INT + XA_POS])
    x[X_FBELT_EXT] = f_e
    x[X_FBELT_INT] = f_i


@njit(cache=True, inline="always")
def _valve_travel(p, base, spool, command, lock):
    """Largest spool travel from null [%] this scan (0 for a locked valve)."""
    if lock >= 0.5:
        return 0.0
    offset = p[base + A_OFFSET]
    return max(abs(spool - offset), abs(min(max(command, -100.0), 100.0) - offset))


@njit(cache=True, inline="always")
def _substep_count(x, p, dt_s, cmd_e, cmd_i, lock_e, lock_i):
    """RK4 steps for this scan: the least asked, or what the stiffness bounds need."""
    n = max(int(p[P_SUBSTEPS]), int(math.ceil(p[P_MECH_OMEGA_MAX] * dt_s / STABLE_STEP)))
    travel = max(_valve_travel(p, P_ACT_EXT, x[X_EXT + XA_SPOOL], cmd_e, lock_e),
                 _valve_travel(p, P_ACT_INT, x[X_INT + XA_SPOOL], cmd_i, lock_i))
    flow_bound = min(travel * p[P_QTAB_MAX_RATIO], 100.0)  # q(x) <= ratio * |x|
    n_orifice = int(math.ceil(flow_bound * p[P_ORIFICE_STIFFNESS] * dt_s / STABLE_STEP))
    return min(max(n, n_orifice), _MAX_SUBSTEPS)


# ----------------------------------------------------------------------------- slow part
@njit(cache=True, fastmath=HOT_MATH, inline="always")
def _slow_update(x, u, p, dt_s):
    """Drive, belt travel and lateral motion, once per scan; caches the output-side values."""
    if u[U_TYRE_SLIP_DEG] != x[X_SLIP_ANGLE_DEG]:  # trigonometry only when the angle changes
        x[X_SLIP_ANGLE_DEG] = u[U_TYRE_SLIP_DEG]
        x[X_SIN_SLIP] = math.sin(math.radians(u[U_TYRE_SLIP_DEG]))
        x[X_COS_SLIP] = math.cos(math.radians(u[U_TYRE_SLIP_DEG]))
    f_xi, f_eta = tyre_forces(u[U_TYRE_FZ], x[X_SIN_SLIP], x[X_COS_SLIP], u[U_TYRE_MU_X], u[U_TYRE_MU_Y])
    radius = p[P_ROLLER_R]
    omega_before = x[X_OMEGA]
    omega, integral, reference, torque = drive_update(
        p, omega_before, x[X_DRV_INTEGRAL], x[X_DRV_REFERENCE], u[U_DRIVE_ENABLE], u[U_SPEED_REF_RPM],
        u[U_DRIVE_LIMIT_RPM], f_xi * radius, dt_s)
    omega_mid = 0.5 * (omega_before + omega)
    x[X_OMEGA] = omega
    x[X_DRV_INTEGRAL] = integral
    x[X_DRV_REFERENCE] = reference
    x[X_DRV_TORQUE] = torque
    length = p[P_BELT_LENGTH]
    travel = x[X_BELT_TRAVEL] + radius * omega_mid * dt_s
    if travel >= length or travel < 0.0:
        travel -= length * math.floor(travel / length)
    x[X_BELT_TRAVEL] = travel
    x[X_RIPPLE] = ripple_mm(p, travel)
    pos_e = x[X_EXT + XA_POS]
    pos_i = x[X_INT + XA_POS]
    f_e = x[X_FBELT_EXT]
    f_i = x[X_FBELT_INT]
    wet = u[U_CONTACT_WET] >= 0.5
    grip = lateral_grip_n(p, f_e + f_i, u[U_CONTACT_WET])
    slip = lateral_slip_mm_s(p, f_eta, grip)
    eta = x[X_ETA] + (drift_rate_mm_s(p, pos_e, pos_i, omega_mid) + slip) * dt_s
    centre = p[P_ETA_CENTRE_MM]
    limit = p[P_ETA_RUNOFF_MM]
    x[X_ETA] = min(max(eta, centre - limit), centre + limit)
    x[X_SLIP] = slip
    x[X_TYRE_LONG] = f_xi
    x[X_TYRE_LAT] = f_eta
    x[X_LAT_GRIP] = grip
    if f_xi > 0.0:  # the tyre brakes the belt
        factor = p[P_BRAKE_GRIP_WET] if wet else p[P_BRAKE_GRIP_DRY]
    else:
        factor = p[P_PULL_GRIP_WET] if wet else p[P_PULL_GRIP_DRY]
    grip_long = factor * 0.5 * max(f_e + f_i, 0.0)
    if grip_long > 0.0:
        x[X_LONG_GRIP_RATIO] = min(abs(f_xi) / grip_long, NO_GRIP_RATIO)
    else:
        x[X_LONG_GRIP_RATIO] = 0.0 if f_xi == 0.0 else NO_GRIP_RATIO


# ----------------------------------------------------------------------------- kernels
# No reference-counting runtime: step allocates nothing (an allocation would not compile), and
# with it numba keeps reference-count calls on the array arguments of the inlined helpers, which
# the optimiser cannot remove and which spill every live register (about 20 % of a scan).
# error_model="numpy": no division-by-zero checks (IEEE results instead of an exception).
@njit(cache=True, fastmath=HOT_MATH, error_model="numpy", _nrt=False)
def step(x, u, p, dt_s):
    """Advance the plant by one scan of dt_s seconds (in place)."""
    cmd_e = u[U_VALVE_EXT]
    cmd_i = u[U_VALVE_INT]
    lock_e = u[U_LOCK_EXT]
    lock_i = u[U_LOCK_INT]
    n = _substep_count(x, p, dt_s, cmd_e, cmd_i, lock_e, lock_i)
    h = dt_s if n == 1 else dt_s / n  # the division would head the step's dependency chain
    for _ in range(n):
        _substep(x, p, h, cmd_e, cmd_i, lock_e, lock_i)
    x[X_SUBSTEPS_USED] = n
    _slow_update(x, u, p, dt_s)
    draw_noise(p, x, X_NOISE)


@njit(cache=True)
def refresh(x, u, p):
    """Recompute the cached output-side values without advancing time (for a fresh state)."""
    x[X_FBELT_EXT], x[X_FBELT_INT] = belt_forces(p, x[X_EXT + XA_POS], x[X_INT + XA_POS])
    travel = x[X_BELT_TRAVEL]
    omega = x[X_OMEGA]
    eta = x[X_ETA]
    integral = x[X_DRV_INTEGRAL]
    reference = x[X_DRV_REFERENCE]
    torque = x[X_DRV_TORQUE]
    _slow_update(x, u, p, 0.0)
    x[X_BELT_TRAVEL], x[X_OMEGA], x[X_ETA] = travel, omega, eta
    x[X_DRV_INTEGRAL], x[X_DRV_REFERENCE], x[X_DRV_TORQUE] = integral, reference, torque


@njit(cache=True, error_model="numpy", inline="always")
def output(x, u, p, t_s, y):
    """Write the plant's signals into y (see OUTPUTS; pressures gauge, bar)."""
    atm = p[P_ATM_PA]
    bias = pressure_bias_bar(p, t_s)
    pos_e = x[X_EXT + XA_POS]
    pos_i = x[X_INT + XA_POS]
    y[Y_POS_EXT] = 1e3 * pos_e
    y[Y_POS_INT] = 1e3 * pos_i
    y[Y_VEL_EXT] = 1e3 * x[X_EXT + XA_VEL]
    y[Y_VEL_INT] = 1e3 * x[X_INT + XA_VEL]
    y[Y_PUP_EXT] = (x[X_EXT + XA_PUP] - atm) * _BAR_PER_PA
    y[Y_PDW_EXT] = (x[X_EXT + XA_PDW] - atm) * _BAR_PER_PA
    y[Y_PUP_INT] = (x[X_INT + XA_PUP] - atm) * _BAR_PER_PA
    y[Y_PDW_INT] = (x[X_INT + XA_PDW] - atm) * _BAR_PER_PA
    y[Y_FBELT_EXT] = x[X_FBELT_EXT]
    y[Y_FBELT_INT] = x[X_FBELT_INT]
    eta = x[X_ETA]
    noise = X_NOISE
    y[Y_ETA] = eta
    y[Y_ETA_MEAS] = measured_lateral_mm(p, eta, x[X_RIPPLE], x[noise + NOISE_MICROMETER])
    rpm = x[X_OMEGA] * RPM_PER_RAD_S
    y[Y_SPEED_RPM] = rpm
    y[Y_BELT_KMH] = x[X_OMEGA] * p[P_ROLLER_R] * _KM_H_PER_M_S
    y[Y_MISALIGN] = misalignment_mm(p, pos_e, pos_i)
    y[Y_CAV_COUNT] = x[X_CAV_COUNT]
    y[Y_POS_EXT_MEAS] = measured_position_mm(p, y[Y_POS_EXT], x[noise + NOISE_POS_EXT])
    y[Y_POS_INT_MEAS] = measured_position_mm(p, y[Y_POS_INT], x[noise + NOISE_POS_INT])
    y[Y_PUP_EXT_MEAS] = measured_pressure_bar(p, y[Y_PUP_EXT], x[noise + NOISE_P_UP_EXT], bias)
    y[Y_PDW_EXT_MEAS] = measured_pressure_bar(p, y[Y_PDW_EXT], x[noise + NOISE_P_DW_EXT], bias)
    y[Y_PUP_INT_MEAS] = measured_pressure_bar(p, y[Y_PUP_INT], x[noise + NOISE_P_UP_INT], bias)
    y[Y_PDW_INT_MEAS] = measured_pressure_bar(p, y[Y_PDW_INT], x[noise + NOISE_P_DW_INT], bias)
    y[Y_SPEED_MEAS] = measured_speed_rpm(p, rpm, x[noise + NOISE_SPEED])
    # gauge pressures times areas, as the bench (and the PLC) estimate the thrust
    y[Y_THRUST_EXT] = (x[X_EXT + XA_PUP] - atm) * p[P_ACT_EXT + A_AREA_UP] - (x[X_EXT + XA_PDW] - atm) * p[P_ACT_EXT + A_AREA_DW]
    y[Y_THRUST_INT] = (x[X_INT + XA_PUP] - atm) * p[P_ACT_INT + A_AREA_UP] - (x[X_INT + XA_PDW] - atm) * p[P_ACT_INT + A_AREA_DW]
    y[Y_SPOOL_EXT] = x[X_EXT + XA_SPOOL]
    y[Y_SPOOL_INT] = x[X_INT + XA_SPOOL]
    y[Y_DRIVE_TORQUE] = x[X_DRV_TORQUE]
    y[Y_TYRE_LONG] = x[X_TYRE_LONG]
    y[Y_TYRE_LAT] = x[X_TYRE_LAT]
    y[Y_LAT_GRIP] = x[X_LAT_GRIP]
    y[Y_LAT_SLIP] = x[X_SLIP]
    y[Y_LONG_GRIP_RATIO] = x[X_LONG_GRIP_RATIO]
    y[Y_RUN_OFF] = 1.0 if abs(eta - p[P_ETA_CENTRE_MM]) >= p[P_ETA_RUNOFF_MM] else 0.0
    y[Y_BELT_STRESS] = belt_stress_mpa(p, pos_e, pos_i, x[X_OMEGA] * p[P_ROLLER_R])
    y[Y_EDGE_STRETCH] = edge_stretch_min_mm(p, pos_e, pos_i)
    y[Y_PIN_EXT] = x[X_PIN_EXT]
    y[Y_PIN_INT] = x[X_PIN_INT]
    y[Y_VOL_UP_EXT] = 1e6 * x[X_EXT + XA_VOL_UP]
    y[Y_VOL_DW_EXT] = 1e6 * x[X_EXT + XA_VOL_DW]
    y[Y_VOL_UP_INT] = 1e6 * x[X_INT + XA_VOL_UP]
    y[Y_VOL_DW_INT] = 1e6 * x[X_INT + XA_VOL_DW]
    y[Y_SUBSTEPS] = x[X_SUBSTEPS_USED]


# ----------------------------------------------------------------------------- C-callable wrappers for the rig
@cfunc(STEP_SIGNATURE, cache=True)
def step_c(x, nx, u, nu, p, n_p, dt_s):
    step(carray(x, nx), carray(u, nu), carray(p, n_p), dt_s)


@cfunc(OUTPUT_SIGNATURE, cache=True)
def output_c(x, nx, u, nu, p, n_p, t_s, y, ny):
    output(carray(x, nx), carray(u, nu), carray(p, n_p), t_s, carray(y, ny))
