"""Metrics computed from traces: step response figures, tracking error.

Functions take time and signal arrays (a Trace's columns) and return plain
numbers in the signal's units, so a check can compare them with a limit.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SETTLING_BAND = 0.05  # the 5 % band of the requirements (brief section 4)


@dataclass(frozen=True)
class StepMetrics:
    settling_time_5pct_s: float  # from the step until the signal stays in the 5 % band
    overshoot_pct: float  # largest excursion beyond the target, % of the step
    steady_state_error: float  # target minus the mean of the final window, signal units
    rise_time_10_90_s: float


def step_metrics(t_s: np.ndarray, signal: np.ndarray, step_time_s: float, initial: float, target: float,
                 final_window_s: float, resolution: float = 0.0) -> StepMetrics:
    """Figures of a step from `initial` to `target` applied at step_time_s.

    `resolution`: the count of the sensor that the loop under test reads, in the
    signal's units. The settling band is then widened by half a count: a loop that
    sees whole counts cannot place the signal closer than that, and a step whose 5 %
    band is a few counts wide would otherwise be judged on fractions of one."""
    after = t_s >= step_time_s - 1e-12
    t, y = t_s[after] - step_time_s, signal[after]
    size = target - initial
    if size == 0.0 or len(t) == 0:
        raise ValueError("a step needs a non-zero size and samples after it")
    if resolution < 0.0:
        raise ValueError(f"a sensor resolution is not negative (got {resolution})")
    progress = (y - initial) / size  # 0 before, 1 at the target
    outside = np.abs(progress - 1.0) > SETTLING_BAND + 0.5 * resolution / abs(size)
    if outside[-1]:
        settling = float("inf")  # never settled within the run
    else:
        last_outside = np.nonzero(outside)[0]
        settling = float(t[last_outside[-1] + 1]) if len(last_outside) else 0.0
    overshoot = max(0.0, float(np.max(progress)) - 1.0) * 100.0
    final = y[t >= t[-1] - final_window_s]
    return StepMetrics(
        settling_time_5pct_s=settling,
        overshoot_pct=overshoot,
        steady_state_error=float(target - np.mean(final)),
        rise_time_10_90_s=_crossing(t, progress, 0.9) - _crossing(t, progress, 0.1),
    )


def _crossing(t: np.ndarray, progress: np.ndarray, level: float) -> float:
    above = np.nonzero(progress >= level)[0]
    return float(t[above[0]]) if len(above) else float("inf")


def tracking_error(t_s: np.ndarray, reference: np.ndarray, signal: np.ndarray, start_s: float, stop_s: float) -> float:
    """Largest |reference - signal| over [start_s, stop_s)."""
    window = (t_s >= start_s) & (t_s < stop_s)
    if not np.any(window):
        raise ValueError(f"no samples in [{start_s}, {stop_s}) s")
    return float(np.max(np.abs(reference[window] - signal[window])))
