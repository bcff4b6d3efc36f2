"""Cylinder chambers: effective bulk modulus of the oil and the continuity law.

Brief 3.2, with both flows positive into their chamber and v positive when
extending:

    (V_up / E_ef(p_up)) dp_up/dt = Q_up - S_up v,   V_up = V0_up + S_up x
    (V_dw / E_ef(p_dw)) dp_dw/dt = Q_dw + S_dw v,   V_dw = V0_dw + S_dw (stroke - x)

E_ef(p) (Kim & Murrenhoff, see `params.effective_bulk_modulus_pa`) is
evaluated from a table uniform in absolute pressure, interpolated linearly:
its powers would otherwise be most of the cost of an evaluation. Pressures
are absolute [Pa]; below the cavitation pressure a chamber cannot fall.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from sil.plant.params import P_CAV_PA, P_ETAB_INV_STEP, P_ETAB_TOP, ETAB_START


@njit(cache=True, inline="always")
def bulk_modulus(p, pressure_pa):
    """E_ef at an absolute pressure [Pa], from the table in p (clamped at its ends)."""
    # clamped, branch-free: at the top the last interval is extrapolated by at most one step;
    # an unsigned index (f >= 0) spares the compiled code numba's negative-index wraparound
    f = min(max(pressure_pa * p[P_ETAB_INV_STEP], 0.0), p[P_ETAB_TOP])
    i = np.uint64(f)
    j = np.uint64(ETAB_START) + np.uint64(2) * i  # (value, slope) pairs: params.with_slopes
    return p[j] + (f - i) * p[j + np.uint64(1)]


@njit(cache=True, inline="always")
def pressure_rate(p, pressure_pa, inv_volume_m3, net_inflow_m3_s):
    """dp/dt of a chamber [Pa/s] from 1/V; zero when cavitating and still emptying."""
    rate = bulk_modulus(p, pressure_pa) * inv_volume_m3 * net_inflow_m3_s
    if pressure_pa <= p[P_CAV_PA] and rate < 0.0:
        return 0.0
    return rate
