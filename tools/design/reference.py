"""Reference implementations of the two discrete controllers, as the ST runs them.

Plain difference equations in the ST's precision (position: REAL = float32,
centring: LREAL = float64), with the output limit and the clamping
anti-windup of the FBs, so a test can compare a compiled FB scan by scan
with these. The position reference mirrors plc/POUs/Control/FB_PositionController.st;
the centring reference is the usage the ST_CentringControllerDesign header
prescribes.

The recursions live in numba kernels over arrays (a long run of the
centring loop is 10^6 scans); `step()` runs the same kernel for one scan.
The kernels use no literals: every operand has the state's dtype, so a
float32 kernel rounds each product and sum to float32 like the PLC's REAL
arithmetic.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from tools.design.discretize import ControllerDesign, centring_design, position_design

__all__ = [
    "PositionControllerReference",
    "CentringControllerReference",
    "measure_frequency_response",
    "FrequencyResponse",
]


def _position_kernel(coefficients, limit, state, errors, commands, saturated):  # pragma: no cover - jitted
    """coefficients = [IntegratorGain, LagPole, LagGain]; state = [Integral, Lag, PreviousError]."""
    integrator_gain = coefficients[0]
    lag_pole = coefficients[1]
    lag_gain = coefficients[2]
    integral = state[0]
    lag = state[1]
    previous = state[2]
    for k in range(errors.shape[0]):
        error = errors[k]
        error_sum = error + previous
        previous = error
        lag = lag_pole * lag + lag_gain * error_sum
        integral_next = integral + integrator_gain * error_sum
        unlimited = integral_next + lag
        if unlimited > limit:
            commands[k] = limit
            saturated[k] = True
            if integral_next < integral:
                integral = integral_next
        elif unlimited < -limit:
            commands[k] = -limit
            saturated[k] = True
            if integral_next > integral:
                integral = integral_next
        else:
            commands[k] = unlimited
            saturated[k] = False
            integral = integral_next
    state[0] = integral
    state[1] = lag
    state[2] = previous


def _centring_kernel(coefficients, limit, state, scheduled_errors, outputs, saturated):  # pragma: no cover - jitted
    """coefficients = [IntegratorGain, Pole1, Gain1, Pole2, Gain2];
    state = [Integral, Section1, Section2, PreviousScheduledError]."""
    integrator_gain = coefficients[0]
    pole1 = coefficients[1]
    gain1 = coefficients[2]
    pole2 = coefficients[3]
    gain2 = coefficients[4]
    integral = state[0]
    section1 = state[1]
    section2 = state[2]
    previous = state[3]
    for k in range(scheduled_errors.shape[0]):
        scheduled = scheduled_errors[k]
        error_sum = scheduled + previous
        previous = scheduled
        section1 = pole1 * section1 + gain1 * error_sum
        section2 = pole2 * section2 + gain2 * error_sum
        integral_next = integral + integrator_gain * error_sum
        unlimited = integral_next + section1 + section2
        if unlimited > limit:
            outputs[k] = limit
            saturated[k] = True
            if integral_next < integral:
                integral = integral_next
        elif unlimited < -limit:
            outputs[k] = -limit
            saturated[k] = True
            if integral_next > integral:
                integral = integral_next
        else:
            outputs[k] = unlimited
            saturated[k] = False
            integral = integral_next
    state[0] = integral
    state[1] = section1
    state[2] = section2
    state[3] = previous


_position_jit = numba.njit(cache=False)(_position_kernel)
_centring_jit = numba.njit(cache=False)(_centring_kernel)


class PositionControllerReference:
    """FB_PositionController's control law in float32, scan by scan or over arrays.

    Errors and commands: e = reference - position [mm], command [% of full
    scale], limited to +-command_limit_pct with clamping anti-windup. The
    enable and range checks of the FB are not modelled (they only reset).
    """

    dtype = np.float32

    def __init__(self, design: ControllerDesign | None = None, command_limit_pct: float = 30.0) -> None:
        self.design = design or position_design()
        d = self.design
        self.coefficients = np.array([d.integrator_gain, d.poles[0], d.gains[0]], dtype=self.dtype)
        self.limit = self.dtype(command_limit_pct)
        self.state = np.zeros(3, dtype=self.dtype)  # Integral_pct, Lag_pct, PreviousError_mm
        self.saturated = False

    def reset(self) -> None:
        self.state[:] = 0
        self.saturated = False

    @property
    def integral_pct(self) -> float:
        return float(self.state[0])

    def step(self, reference_mm: float, position_mm: float) -> float:
        """One scan: returns the command [%] (a float32 value)."""
        error = np.array([self.dtype(reference_mm) - self.dtype(position_mm)], dtype=self.dtype)
        return float(self.run(error)[0])

    def run(self, errors_mm: np.ndarray) -> np.ndarray:
        """Scans over an error sequence [mm]; returns the float32 commands [%]."""
        errors = np.ascontiguousarray(errors_mm, dtype=self.dtype)
        commands = np.empty_like(errors)
        saturated = np.zeros(errors.shape, dtype=np.bool_)
        _position_jit(self.coefficients, self.limit, self.state, errors, commands, saturated)
        if errors.size:
            self.saturated = bool(saturated[-1])
        return commands


class CentringControllerReference:
    """The centring control law in float64 (LREAL), as ST_CentringControllerDesign prescribes.

    Input: the error e = eta_ref - eta [mm] and the roller speed n [rpm],
    signed, its magnitude already bounded from below by the caller (the
    FB's bound); the schedule
    En = e/n is applied ahead of the states. Output dxi_ref [mm], limited to
    +-output_limit_mm with clamping anti-windup on the integrator.
    """

    dtype = np.float64

    def __init__(self, design: ControllerDesign | None = None, output_limit_mm: float = 4.0) -> None:
        self.design = design or centring_design()
        d = self.design
        self.coefficients = np.array(
            [d.integrator_gain, d.poles[0], d.gains[0], d.poles[1], d.gains[1]], dtype=self.dtype
        )
        self.limit = self.dtype(output_limit_mm)
        self.state = np.zeros(4, dtype=self.dtype)  # Integral, Section1, Section2, previous En
        self.saturated = False

    def reset(self) -> None:
        self.state[:] = 0
        self.saturated = False

    @property
    def integral_mm(self) -> float:
        return float(self.state[0])

    def step(self, error_mm: float, speed_rpm: float) -> float:
        """One scan: returns dxi_ref [mm]."""
        return float(self.run(np.array([error_mm]), np.array([speed_rpm]))[0])

    def run(self, errors_mm: np.ndarray, speeds_rpm: np.ndarray | float) -> np.ndarray:
        """Scans over errors [mm] at speeds [rpm] (array or one value); returns dxi_ref [mm]."""
        errors = np.asarray(errors_mm, dtype=self.dtype)
        speeds = np.broadcast_to(np.asarray(speeds_rpm, dtype=self.dtype), errors.shape)
        if np.any(~(np.abs(speeds) > 0.0)):
            raise ValueError("roller speed must be non-zero: the FB bounds its magnitude before dividing")
        return self.run_scheduled(errors / speeds)

    def run_scheduled(self, scheduled_errors: np.ndarray) -> np.ndarray:
        """Scans over scheduled errors En = e/n [mm/rpm]; returns dxi_ref [mm]."""
        scheduled = np.ascontiguousarray(scheduled_errors, dtype=self.dtype)
        outputs = np.empty_like(scheduled)
        saturated = np.zeros(scheduled.shape, dtype=np.bool_)
        _centring_jit(self.coefficients, self.limit, self.state, scheduled, outputs, saturated)
        if scheduled.size:
            self.saturated = bool(saturated[-1])
        return outputs


class CentringReferenceFilter:
    """The centring FB's reference filter in float64: R_f[k] = a R_f[k-1] + g (r[k] + r[k-1]).

    Starts at rest on `initial_mm` (the FB rests it on the reference when disabled or preset).
    """

    def __init__(self, design: ControllerDesign | None = None, initial_mm: float = 0.0) -> None:
        d = design or centring_design()
        self.pole, self.gain = d.reference_pole, d.reference_gain
        self.value = self.previous = float(initial_mm)

    def step(self, reference_mm: float) -> float:
        """One scan: the filtered reference [mm]."""
        self.value = self.pole * self.value + self.gain * (reference_mm + self.previous)
        self.previous = float(reference_mm)
        return self.value


@dataclass(frozen=True)
class FrequencyResponse:
    """Measured response at exact frequencies [Hz] (snapped to whole periods of the window)."""

    frequency_hz: np.ndarray
    response: np.ndarray  # complex, output per input

    @property
    def omega_rad_s(self) -> np.ndarray:
        return 2.0 * math.pi * self.frequency_hz


def measure_frequency_response(
    run,
    frequencies_hz: np.ndarray,
    period_s: float,
    settle_s: float,
    amplitude: float,
    min_periods: int = 4,
    reset=None,
) -> FrequencyResponse:
    """Drive `run(inputs) -> outputs` with sines and demodulate over whole periods.

    Each frequency is snapped so that the analysis window (at least
    min_periods periods) holds a whole number of periods; the first settle_s
    seconds (transients of the sections) are discarded. A constant offset,
    such as an integrator's response to a sine started at zero, falls out of
    the demodulation over whole periods.
    """
    exact, responses = [], []
    for f in np.asarray(frequencies_hz, dtype=float):
        if reset is not None:
            reset()
        window = int(math.ceil(min_periods / (f * period_s)))
        cycles = max(min_periods, round(f * period_s * window))
        f_exact = cycles / (window * period_s)
        settle = int(math.ceil(settle_s / period_s))
        k = np.arange(settle + window)
        phase = 2.0 * math.pi * f_exact * period_s * k
        u = amplitude * np.sin(phase)
        y = np.asarray(run(u), dtype=float)
        tail = slice(settle, settle + window)
        carrier = np.exp(-1j * phase[tail])
        responses.append(np.sum(y[tail] * carrier) / np.sum(u[tail] * carrier))
        exact.append(f_exact)
    return FrequencyResponse(np.array(exact), np.array(responses))
