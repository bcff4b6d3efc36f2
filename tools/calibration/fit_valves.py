"""Fit each valve's offset and gain to the bench's constant-command table.

    python -m tools.calibration.fit_valves [--knee PCT] [--params FILE.toml]

Brief 3.6 gives the free-piston extension velocity at 0.1, 0.3, 0.5, 1 and
2 V. Only the 0.5 V and 1 V rows are fitted (two numbers per valve: the
command at hydraulic null and the flow scale against the shared
characteristic); 0.1, 0.3 and 2 V are predictions. The fit runs the full
plant open loop (sil.plant.calibration.free_piston_run), so friction,
leakage and chamber compliance are all in it. It prints the fitted values
(paste them into sil/plant/params.py, `_default_valve_ext/int`), the
resulting table, and the fit's standard errors (`fit_standard_errors`: the
ranges of the bench-uncertainty set, docs/uncertainty.md).
"""
from __future__ import annotations

import argparse
import math
import sys
from dataclasses import replace

import numpy as np
from scipy.optimize import brentq

from sil.plant.calibration import (BENCH_VELOCITIES, FIT_ROWS_V, VOLT_TO_PCT, format_velocity_table,
                                   free_piston_run, valve_velocity_table)
from sil.plant.params import PlantParams, ValveParams, load_params, to_vector
from tools.errors import TtbError


def _with_valve(params: PlantParams, which: str, offset_pct: float, gain: float) -> PlantParams:
    field = "valve_ext" if which == "ext" else "valve_int"
    return replace(params, **{field: replace(getattr(params, field), offset_pct=offset_pct, gain=gain)})


class FitFailed(TtbError, RuntimeError):
    """The fit did not reproduce the rows it was fitted on."""


OFFSET_SCAN_PCT = np.arange(-2.0, 8.01, 0.25)  # where the null of a valve may plausibly sit
ROW_TOLERANCE = 1e-3  # a fit must reproduce its rows to 0.1 %


def _velocity(params: PlantParams, which: str, offset: float, gain: float, command_pct: float) -> float:
    trial = _with_valve(params, which, offset, gain)
    return free_piston_run(trial, which, command_pct, p=to_vector(trial)).steady_velocity_mm_s


def _gain_for(params: PlantParams, which: str, offset: float, command_pct: float, bench: float) -> float:
    """The gain that puts the velocity at `command_pct` on the bench's (fixed point: velocity is nearly
    proportional to the gain; the leakage's share is not)."""
    gain = getattr(params, f"valve_{which}").gain
    for _ in range(8):
        velocity = _velocity(params, which, offset, gain, command_pct)
        if velocity <= 0.0:
            return math.nan  # no motion at this offset: the row cannot be met
        step = bench / velocity
        gain *= step
        if abs(step - 1.0) < 1e-6:
            break
    return gain


def fit_valve(params: PlantParams, which: str) -> ValveParams:
    """Offset and gain of one valve that reproduce the fitted rows (0.5 V and 1 V).

    For each trial offset the gain is solved for the 1 V row; the offset is then
    the root of the 0.5 V row's error, bracketed by a scan and found by Brent's
    method. Raises FitFailed if no offset in the scan reproduces both rows."""
    column = 1 if which == "ext" else 2
    (low_cmd, low_bench), (high_cmd, high_bench) = sorted(
        (row[0] * VOLT_TO_PCT, row[column]) for row in BENCH_VELOCITIES if row[0] in FIT_ROWS_V)

    def low_row_error(offset: float) -> float:
        gain = _gain_for(params, which, offset, high_cmd, high_bench)
        if not math.isfinite(gain):
            return math.nan
        return _velocity(params, which, offset, gain, low_cmd) / low_bench - 1.0

    errors = [low_row_error(o) for o in OFFSET_SCAN_PCT]
    brackets = [(a, b) for (a, ea), (b, eb) in zip(zip(OFFSET_SCAN_PCT, errors), zip(OFFSET_SCAN_PCT[1:], errors[1:]))
                if math.isfinite(ea) and math.isfinite(eb) and ea * eb <= 0.0]
    if not brackets:
        raise FitFailed(f"valve_{which}: no offset in {OFFSET_SCAN_PCT[0]}..{OFFSET_SCAN_PCT[-1]} % reproduces "
                        f"the {FIT_ROWS_V} V rows")
    offset = brentq(low_row_error, *brackets[0], xtol=1e-6)
    gain = _gain_for(params, which, offset, high_cmd, high_bench)
    for command, bench in ((low_cmd, low_bench), (high_cmd, high_bench)):
        error = _velocity(params, which, offset, gain, command) / bench - 1.0
        if abs(error) > ROW_TOLERANCE:
            raise FitFailed(f"valve_{which}: the fit misses the {command / VOLT_TO_PCT:g} V row "
                            f"by {100 * error:+.2f} %")
    return replace(getattr(params, f"valve_{which}"), offset_pct=float(offset), gain=float(gain))


def fit_valves(params: PlantParams) -> PlantParams:
    """`params` with both valves fitted."""
    for which in ("ext", "int"):
        valve = fit_valve(params, which)
        params = _with_valve(params, which, valve.offset_pct, valve.gain)
    return params


OFFSET_STEP_PCT = 0.01  # central differences of the Jacobian
GAIN_STEP = 0.001


def fit_standard_errors(params: PlantParams, which: str) -> tuple[float, float]:
    """Standard errors (offset [%], gain) of one valve's fitted values in `params`.

    The fit meets its two rows exactly, so their own residuals say nothing; the scatter
    is judged on every row of the table with motion (0.3, 0.5, 1 and 2 V): the residual
    variance s^2 = RSS / (n - 2) in mm/s, and the covariance s^2 (J^T J)^-1 of a
    least-squares fit, J the velocities' derivatives by offset and gain at the fitted values
    (central differences through the full plant)."""
    column = 1 if which == "ext" else 2
    rows = [(row[0] * VOLT_TO_PCT, row[column]) for row in BENCH_VELOCITIES if row[column] > 0.0]
    valve = getattr(params, f"valve_{which}")

    def velocities(offset: float, gain: float) -> np.ndarray:
        return np.array([_velocity(params, which, offset, gain, command) for command, _ in rows])

    bench = np.array([velocity for _, velocity in rows])
    residuals = velocities(valve.offset_pct, valve.gain) - bench
    jacobian = np.column_stack([
        (velocities(valve.offset_pct + OFFSET_STEP_PCT, valve.gain)
         - velocities(valve.offset_pct - OFFSET_STEP_PCT, valve.gain)) / (2.0 * OFFSET_STEP_PCT),
        (velocities(valve.offset_pct, valve.gain + GAIN_STEP)
         - velocities(valve.offset_pct, valve.gain - GAIN_STEP)) / (2.0 * GAIN_STEP)])
    variance = float(residuals @ residuals) / (len(rows) - 2)
    sigma_offset, sigma_gain = np.sqrt(np.diag(variance * np.linalg.inv(jacobian.T @ jacobian)))
    return float(sigma_offset), float(sigma_gain)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tools.calibration.fit_valves",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--params", metavar="FILE.toml", help="start from this parameter overlay")
    parser.add_argument("--knee", type=float, metavar="PCT", help="knee of the shared characteristic [%% command]")
    args = parser.parse_args(argv)
    params = load_params(args.params) if args.params else PlantParams()
    if args.knee is not None:
        params = replace(params, valve_type=replace(params.valve_type, knee_pct=args.knee))
    try:
        fitted = fit_valves(params)
    except FitFailed as exc:
        print(f"fit_valves: {exc}", file=sys.stderr)
        return 1
    print("Fitted on the 0.5 V and 1 V rows (brief 3.6):")
    for which in ("ext", "int"):
        v = getattr(fitted, f"valve_{which}")
        print(f"  valve_{which}: offset_pct = {v.offset_pct:.4f}   gain = {v.gain:.4f}")
    print()
    print("Standard errors (least squares over the rows with motion, docs/uncertainty.md):")
    for which in ("ext", "int"):
        sigma_offset, sigma_gain = fit_standard_errors(fitted, which)
        print(f"  valve_{which}: offset_pct +- {sigma_offset:.3f}   gain +- {sigma_gain:.4f}   (1 sigma)")
    print()
    rows = valve_velocity_table(fitted)
    print(format_velocity_table(rows))
    print()
    for r in rows:
        if r["command_v"] in (0.1, 0.3):
            print(f"  {r['command_v']:.1f} V, mean over 10 s: ext {r['ext_mean_10s']:.3f} mm/s, "
                  f"int {r['int_mean_10s']:.3f} mm/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
