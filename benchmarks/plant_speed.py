"""How fast the plant runs: simulated seconds per wall second, one core.

    python benchmarks/plant_speed.py [--seconds 20] [--substeps N]

The plant is held at the tensioned working point (both pistons near 40 kN)
with a small sinusoidal valve command on both actuators, the belt at
150 km/h and a tyre load on it: every part of the model is active. Each
scan calls output() then step(), as the rig's lockstep loop does; the loop
is timed twice, calling the kernels directly (njit) and by address through
the C wrappers the rig uses. Compilation and a warm-up run come first.
"""
from __future__ import annotations

import argparse
import math
import time
from dataclasses import replace

import numpy as np
from numba import njit

from sil.plant import PlantParams, build_plant, seed_plant
from sil.plant.equilibrium import positions_for_thrust, tensioned_state
from sil.plant.model import (INPUTS, OUTPUTS, U_DRIVE_ENABLE, default_inputs, U_SPEED_REF_RPM, U_TYRE_FZ, U_TYRE_MU_Y,
                             U_TYRE_SLIP_DEG, U_VALVE_EXT, U_VALVE_INT, X_DRV_REFERENCE, X_OMEGA, output, step)
from sil.rig.native import call_plant_output, call_plant_step

SCAN_S = 1e-3
SPEED_150_KM_H_RPM = 150.0 / 3.6 / 0.5 * 60.0 / (2.0 * math.pi)


@njit  # not cached: its machine code would embed the plant's, and go stale when the plant changes
def _loop_direct(x, u, p, y, n, hold_e, hold_i):
    for k in range(n):
        t = k * SCAN_S
        wobble = 0.3 * math.sin(2.0 * math.pi * 3.0 * t)
        u[U_VALVE_EXT] = hold_e + wobble
        u[U_VALVE_INT] = hold_i - wobble
        output(x, u, p, t, y)
        step(x, u, p, SCAN_S)


@njit(cache=True)  # calls the plant by address: independent of the plant's code, safe to cache
def _loop_by_address(step_address, output_address, x, u, p, y, n, hold_e, hold_i):
    for k in range(n):
        t = k * SCAN_S
        wobble = 0.3 * math.sin(2.0 * math.pi * 3.0 * t)
        u[U_VALVE_EXT] = hold_e + wobble
        u[U_VALVE_INT] = hold_i - wobble
        call_plant_output(output_address, x, u, p, t, y)
        call_plant_step(step_address, x, u, p, SCAN_S)


def _setup(params: PlantParams):
    plant = build_plant(params)
    pos_e, pos_i = positions_for_thrust(params, 40e3, 40e3)
    x, (hold_e, hold_i) = tensioned_state(params, pos_e, pos_i, plant.params)
    x[X_OMEGA] = x[X_DRV_REFERENCE] = SPEED_150_KM_H_RPM * 2.0 * math.pi / 60.0
    u = default_inputs()
    u[U_DRIVE_ENABLE] = 1.0
    u[U_SPEED_REF_RPM] = SPEED_150_KM_H_RPM
    u[U_TYRE_FZ], u[U_TYRE_SLIP_DEG], u[U_TYRE_MU_Y] = 5000.0, 2.0, 0.9
    return plant, x, u, np.zeros(len(OUTPUTS)), hold_e, hold_i


def measure(params: PlantParams, seconds: float, repeats: int = 5) -> dict[str, float]:
    """Simulated seconds per wall second for both call paths (best of `repeats`)."""
    plant, x, u, y, hold_e, hold_i = _setup(params)
    seed_plant(1)
    n = int(round(seconds / SCAN_S))
    _loop_direct(x.copy(), u.copy(), plant.params, y, 1000, hold_e, hold_i)  # compile / warm up
    _loop_by_address(plant.step_c.address, plant.output_c.address, x.copy(), u.copy(), plant.params, y, 1000,
                     hold_e, hold_i)
    result = {}
    for name, run in (("direct", lambda xx: _loop_direct(xx, u.copy(), plant.params, y, n, hold_e, hold_i)),
                      ("by_address", lambda xx: _loop_by_address(plant.step_c.address, plant.output_c.address,
                                                                 xx, u.copy(), plant.params, y, n, hold_e, hold_i))):
        best = math.inf
        for _ in range(repeats):
            xx = x.copy()
            started = time.perf_counter()
            run(xx)
            best = min(best, time.perf_counter() - started)
            if not np.all(np.isfinite(xx)):
                raise SystemExit("the benchmark run diverged")
        result[name] = seconds / best
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seconds", type=float, default=20.0, help="simulated seconds per timed run")
    parser.add_argument("--substeps", type=int, help="RK4 steps per scan (default: the parameter set's)")
    args = parser.parse_args()
    params = PlantParams()
    if args.substeps:
        params = replace(params, integration=replace(params.integration, substeps=args.substeps))
    figures = measure(params, args.seconds)
    print(f"plant speed, {params.integration.substeps} RK4 sub-steps per 1 ms scan, one core:")
    for name, factor in figures.items():
        print(f"  {name:10s} {factor:8.0f} x real time  ({1e9 * SCAN_S / factor:6.0f} ns per scan)")


if __name__ == "__main__":
    main()
