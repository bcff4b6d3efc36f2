"""The proportional valve (brief 3.3): one turbulent orifice per port, a
laminar leakage around hydraulic null, a first-order command lag.

Spool travel is written in % of command, x = s - offset, where s is the
lagged command (80 Hz) and `offset` the command at which this valve's spool
sits at hydraulic null. The shared characteristic q(x) [% of Qn] (a table,
odd-symmetric) is scaled by the valve's gain and each port's gain:

    x > 0:  Q_A = +g_A q K r(p_s - p_A)     Q_B = -g_B q K r(p_B - p_t)
    x < 0:  Q_A = -g_A |q| K r(p_A - p_t)   Q_B = +g_B |q| K r(p_s - p_B)

with K = Qn / sqrt(35 bar) and r(dp) = sqrt(|dp|) sign(dp), turned into a
cubic below dp_tr (same value and slope at dp_tr, slope 1.25/sqrt(dp_tr) at
zero) so that dQ/dp stays finite near equal pressures.

Leakage: each of the four lands (P-A, A-T, P-B, B-T) passes a laminar flow
G dp. At null all four conduct G0; within the leakage band the opening
lands conduct G0 (1 + r) and the closing ones G0 (1 - r), r = x / band,
clipped to +-1. At rest this sets p_A + p_B = p_s + p_t (the brief's sum
rule) and a finite pressure gain around null.

A hydraulic lock (brief 5.3) blocks both ports: no flow at all.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from sil.plant.params import (A_K_A, A_K_B, A_LEAK_2G, A_LEAK_DIFF, A_LEAK_SUM, A_OFFSET, CHARACTERISTIC_POINTS,
                              P_LEAK_BAND_INV, P_QTAB_INV_STEP, P_SUPPLY_PA, P_TANK_PA, P_VALVE_INV_TR, P_VALVE_OMEGA,
                              P_VALVE_SQRT_TR, P_VALVE_TR, QTAB_START)

COMMAND_LIMIT_PCT = 100.0  # +-10 V: the valve electronics saturate there


@njit(cache=True, inline="always")
def spool_rate(p, spool_pct, command_pct):
    """d(spool)/dt [%/s]: first-order lag to the saturated command."""
    c = min(max(command_pct, -COMMAND_LIMIT_PCT), COMMAND_LIMIT_PCT)
    return p[P_VALVE_OMEGA] * (c - spool_pct)


@njit(cache=True, inline="always")
def flow_fraction(p, x_pct):
    """The shared characteristic q(x) [% of Qn] at spool travel x [%]."""
    f = min(abs(x_pct) * p[P_QTAB_INV_STEP], CHARACTERISTIC_POINTS - 1.0)
    i = min(np.uint64(f), np.uint64(CHARACTERISTIC_POINTS - 2))  # unsigned: no negative-index wraparound
    j = np.uint64(QTAB_START) + np.uint64(2) * i  # (value, slope) pairs: params.with_slopes
    q = p[j] + (f - i) * p[j + np.uint64(1)]
    return q if x_pct >= 0.0 else -q


@njit(cache=True, inline="always")
def orifice_root(p, dp):
    """sqrt(|dp|) with the sign of dp; below the transition dp_tr a cubic that joins
    it with equal value and slope and stays finite at dp = 0 (laminar flow)."""
    a = abs(dp)
    if a >= p[P_VALVE_TR]:
        r = math.sqrt(a)
    else:
        z = a * p[P_VALVE_INV_TR]
        r = p[P_VALVE_SQRT_TR] * z * (1.25 - 0.25 * z * z)
    return r if dp >= 0.0 else -r


@njit(cache=True, inline="always")
def valve_opening(p, base, spool_pct, lock):
    """What the flows through one valve need from its spool position: the orifice
    coefficients of ports A and B [m^3/s per sqrt(Pa)], signed with the spool's side,
    and the leakage as L - G p per port (L_A, L_B [m^3/s], G [m^3/s per Pa])."""
    if lock >= 0.5:
        return 0.0, 0.0, 0.0, 0.0, 0.0
    x = spool_pct - p[base + A_OFFSET]
    q = flow_fraction(p, x)
    r = min(max(x * p[P_LEAK_BAND_INV], -1.0), 1.0)
    # the P-A and B-T lands conduct G (1 + r), the A-T and P-B lands G (1 - r), so that
    # G (1 + r) (p_s - p_A) - G (1 - r) (p_A - p_t) = G (p_s + p_t) + r G (p_s - p_t) - 2 G p_A
    # (and alike for B, with -r)
    leak = r * p[base + A_LEAK_DIFF]
    return (p[base + A_K_A] * q, p[base + A_K_B] * q, p[base + A_LEAK_SUM] + leak, p[base + A_LEAK_SUM] - leak,
            p[base + A_LEAK_2G])


@njit(cache=True, inline="always")
def opening_flows(p, opening, p_a, p_b):
    """(Q_A, Q_B) into the cylinder's thrust (A, up) and rod (B, dw) chambers [m^3/s]
    through a valve at the given opening (see `valve_opening`)."""
    k_a, k_b, leak_a, leak_b, leak_g = opening
    ps = p[P_SUPPLY_PA]
    pt = p[P_TANK_PA]
    if k_a >= 0.0:
        q_a = k_a * orifice_root(p, ps - p_a)
        q_b = -k_b * orifice_root(p, p_b - pt)
    else:
        q_a = k_a * orifice_root(p, p_a - pt)
        q_b = -k_b * orifice_root(p, ps - p_b)
    return q_a + (leak_a - leak_g * p_a), q_b + (leak_b - leak_g * p_b)


@njit(cache=True, inline="always")
def port_flows(p, base, spool_pct, p_a, p_b, lock):
    """(Q_A, Q_B) into the thrust and rod chambers [m^3/s] at a spool position."""
    return opening_flows(p, valve_opening(p, base, spool_pct, lock), p_a, p_b)
