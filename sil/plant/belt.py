"""The belt: its reaction on the two cylinders (brief 3.4) and its lateral
drift (brief 3.5).

Reaction. The belt is a bed of springs across its width L; the roller line
runs from the external edge (s = 0) to the internal one (s = 1), where the
travels past contact are d_e = xi_e - xi_0e and d_i = xi_i - xi_0i. A slice
at s is stretched by d(s) = d_e + (d_i - d_e) s and pulls K f(d(s)) ds,
where f is the wrap law: zero while slack, a stiffness rising linearly
from 0 to K over the wrap travel w, then K:

    f(d) = 0 (d <= 0),  d^2 / (2 w) (0 < d < w),  d - w/2 (d >= w)

By the lever rule F_e = K int (1 - s) f ds and F_i = K int s f ds. With both
edges taut past the wrap this is the brief's
    F_e = K (d_e/3 + d_i/6) + const,   F_i = K (d_e/6 + d_i/3) + const
and it stays right when one edge or both are slack (only stretch pulls).
The integrals are closed-form (antiderivatives F1, F2 of f).

Drift. eta_dot = k (dxi - dxi_s) / L_b * R omega, with dxi_s the structural
misalignment, omega the roller speed [rad/s], eta in mm, and dxi in the frame
`belt.drift_frame` selects (the source is inconsistent, brief 3.5 and 6):
"contact" (the default), the difference of the pistons' travels past their
own contact positions (xi_e - xi_0e) - (xi_i - xi_0i); "raw", the raw
difference xi_e - xi_i (which after a force-balanced tensioning sits 5.35 mm
short of the zero-drift point). Both are the raw difference less a constant,
so the kernel takes the raw difference less one zero point (P_DRIFT_ZERO_MM,
structural misalignment plus the frame's offset): the same cost either way.

Stress (brief 2): sigma_b + sigma_cf + sigma_t at the more stretched edge,
sigma_t = E f(d) / (2 l) with l = E t L / K (both strands share the thrust).

Lateral grip (brief 2): F_eta <= 2 (f_s + delta) F_F, F_F the tension of
one strand (half the total thrust). Beyond it the belt slips sideways at a
speed proportional to the excess.
"""
from __future__ import annotations

from numba import njit

from sil.plant.params import (A_CONTACT, P_ACT_EXT, P_ACT_INT, P_BELT_K, P_BELT_K_SIXTH, P_BELT_K_THIRD,
                              P_BELT_K_WRAP_QUARTER, P_BELT_RHO, P_BELT_SIGMA_B, P_BELT_WRAP,
                              P_DRIFT_GAIN, P_EDGE_STRESS,
                              P_FRICTION_DRY, P_FRICTION_WET, P_GRIP_DELTA, P_DRIFT_FRAME_MM, P_DRIFT_ZERO_MM,
                              P_SLIP_GAIN)

_SMALL_TILT_M = 1.0e-7  # below this edge-to-edge difference the integrals use their Taylor form


@njit(cache=True, inline="always")
def wrap_stretch(d, w):
    """f(d) [m]: the stretch that the full stiffness K would need for the same force."""
    if d <= 0.0:
        return 0.0
    if d < w:
        return d * d / (2.0 * w)
    return d - 0.5 * w


@njit(cache=True, inline="always")
def _wrap_slope(d, w):
    if d <= 0.0:
        return 0.0
    if d < w:
        return d / w
    return 1.0


@njit(cache=True, inline="always")
def _wrap_f1(d, w):
    if d <= 0.0:
        return 0.0
    if d < w:
        return d * d * d / (6.0 * w)
    return 0.5 * d * d - 0.5 * w * d + w * w / 6.0


@njit(cache=True, inline="always")
def _wrap_f2(d, w):
    if d <= 0.0:
        return 0.0
    if d < w:
        return d * d * d * d / (24.0 * w)
    return d * d * d / 6.0 - 0.25 * w * d * d + w * w * d / 6.0 - w * w * w / 24.0


@njit(cache=True, inline="always")
def belt_forces(p, pos_ext_m, pos_int_m):
    """(F_e, F_i) [N]: the belt's reaction on the external and internal cylinder."""
    w = p[P_BELT_WRAP]
    a = pos_ext_m - p[P_ACT_EXT + A_CONTACT]
    c = pos_int_m - p[P_ACT_INT + A_CONTACT]
    k = p[P_BELT_K]
    if a >= w and c >= w:  # the working condition: both edges taut past the wrap, the brief's linear law
        # K ((a - w/2) / 3 + (c - w/2) / 6) and its mirror, with the products as parameters
        third, sixth, wrap = p[P_BELT_K_THIRD], p[P_BELT_K_SIXTH], p[P_BELT_K_WRAP_QUARTER]
        return third * a + (sixth * c - wrap), sixth * a + (third * c - wrap)
    b = c - a
    if a <= 0.0 and c <= 0.0:
        return 0.0, 0.0
    if abs(b) < _SMALL_TILT_M:
        mid = a + 0.5 * b
        g1 = wrap_stretch(mid, w)
        g2 = 0.5 * g1 + b * _wrap_slope(mid, w) / 12.0
    else:
        inv_b = 1.0 / b
        f1c = _wrap_f1(c, w)
        g1 = (f1c - _wrap_f1(a, w)) * inv_b
        g2 = (f1c - (_wrap_f2(c, w) - _wrap_f2(a, w)) * inv_b) * inv_b
    return k * (g1 - g2), k * g2


@njit(cache=True, inline="always")
def belt_stress_mpa(p, pos_ext_m, pos_int_m, belt_speed_m_s):
    """Largest belt stress [MPa] (brief 2): bending on the rollers + centrifugal + the
    tight-side stress at the more stretched edge (a tilted roller loads one edge more)."""
    w = p[P_BELT_WRAP]
    edge = max(wrap_stretch(pos_ext_m - p[P_ACT_EXT + A_CONTACT], w),
               wrap_stretch(pos_int_m - p[P_ACT_INT + A_CONTACT], w))
    centrifugal = p[P_BELT_RHO] * belt_speed_m_s * belt_speed_m_s * 1e-6
    return p[P_BELT_SIGMA_B] + centrifugal + p[P_EDGE_STRESS] * edge


@njit(cache=True, inline="always")
def edge_stretch_min_mm(p, pos_ext_m, pos_int_m):
    """The less stretched edge's travel past its contact position [mm]: <= 0 while that edge is slack."""
    return 1e3 * min(pos_ext_m - p[P_ACT_EXT + A_CONTACT], pos_int_m - p[P_ACT_INT + A_CONTACT])


@njit(cache=True, inline="always")
def misalignment_mm(p, pos_ext_m, pos_int_m):
    """dxi [mm] of the drift law in its frame (belt.drift_frame): the raw piston difference
    less the frame's offset (the contact positions' difference, or 0 for the raw frame)."""
    return 1e3 * (pos_ext_m - pos_int_m) - p[P_DRIFT_FRAME_MM]


@njit(cache=True, inline="always")
def drift_rate_mm_s(p, pos_ext_m, pos_int_m, omega_rad_s):
    """eta_dot [mm/s] of the drift law at the piston positions [m] and roller speed omega [rad/s]:
    dxi - dxi_s is the raw difference less the zero point, whichever the frame."""
    return p[P_DRIFT_GAIN] * (1e3 * (pos_ext_m - pos_int_m) - p[P_DRIFT_ZERO_MM]) * omega_rad_s


@njit(cache=True, inline="always")
def lateral_grip_n(p, thrust_total_n, wet):
    """The largest lateral force [N] the belt carries without slipping on the rollers."""
    f_s = p[P_FRICTION_WET] if wet >= 0.5 else p[P_FRICTION_DRY]
    strand_tension = 0.5 * max(thrust_total_n, 0.0)
    return 2.0 * (f_s + p[P_GRIP_DELTA]) * strand_tension


@njit(cache=True, inline="always")
def lateral_slip_mm_s(p, lateral_force_n, grip_n):
    """Sideways slip speed [mm/s] when the lateral force exceeds the grip."""
    excess = abs(lateral_force_n) - grip_n
    if excess <= 0.0:
        return 0.0
    rate = p[P_SLIP_GAIN] * excess
    return rate if lateral_force_n > 0.0 else -rate
