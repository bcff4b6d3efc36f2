"""The roller drive (brief 1): a hydrostatic motor on the driving roller with
its own speed loop, seen by the plant as a set-point input.

Per scan (the drive is slow beside the hydraulics, so explicit Euler at the
scan period is exact enough):

    n_ref ramps towards roller_speed_ref_rpm, limited in magnitude to
          drive_speed_limit_rpm (the PLC's limit input), at the acceleration limit
          (towards 0 at once when drive_enable is 0: the drive brakes)
    T     = PI(n_ref - n), limited to min(T_max, P_max / |omega|)
    J domega/dt = T - b omega - T_load,   T_load = F_xi R (the tyre)

The integrator stops while the torque is saturated (anti-windup).
"""
from __future__ import annotations

from numba import njit

from sil.plant.params import P_DRV_ACC, P_DRV_INV_J, P_DRV_KI, P_DRV_KP, P_DRV_PMAX, P_DRV_TMAX, P_DRV_VISC

RPM_PER_RAD_S = 60.0 / (2.0 * 3.141592653589793)
_MIN_SPEED_FOR_POWER_LIMIT_RAD_S = 1.0  # below this the torque limit alone applies


@njit(cache=True, inline="always")
def drive_update(p, omega, integral, reference, enable, reference_rpm, limit_rpm, load_torque_n_m, dt_s):
    """One scan of the drive: returns (omega [rad/s], integral [N m], ramped reference [rad/s], torque [N m])."""
    if enable >= 0.5:
        limit = max(limit_rpm, 0.0)
        target = min(max(reference_rpm, -limit), limit) / RPM_PER_RAD_S
        step = p[P_DRV_ACC] * dt_s
        reference += min(max(target - reference, -step), step)
    else:
        reference = 0.0
    t_max = p[P_DRV_TMAX]
    speed = abs(omega)
    if speed > _MIN_SPEED_FOR_POWER_LIMIT_RAD_S and t_max * speed > p[P_DRV_PMAX]:
        t_max = p[P_DRV_PMAX] / speed  # the power limit binds (a division only then)
    error = reference - omega
    demand = p[P_DRV_KP] * error + integral
    torque = min(max(demand, -t_max), t_max)
    if torque == demand or demand * error < 0.0:
        integral = min(max(integral + p[P_DRV_KI] * error * dt_s, -t_max), t_max)
    omega += (torque - p[P_DRV_VISC] * omega - load_torque_n_m) * p[P_DRV_INV_J] * dt_s
    return omega, integral, reference, torque
