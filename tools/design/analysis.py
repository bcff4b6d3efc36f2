"""Loop analysis with python-control: margins, sensitivity peaks, step and ramp metrics.

Each loop is analysed twice:

* continuous: L(s) = Gc(s) G(s) with the brief's controller;
* discrete: L(z) = C(z) z^-1 G_zoh(z), with C(z) the realization the ST runs
  (rounded coefficients), the plant sampled with a zero-order hold at the
  task period, and z^-1 for the computation delay (inputs read in one scan
  act on the plant from the next). Frequencies up to the Nyquist frequency;
  time responses at the sampling instants.

Margins are found on a dense logarithmic grid and refined with a root finder
on the exact response, so they do not depend on a polynomial form of the
loop (the centring loop's discrete poles sit within 3.2e-4 of z = 1, where a
transfer-function polynomial loses its digits). A test checks this against
python-control's own `stability_margins` on the continuous loops.

Step metrics use the final value 1 (both loops contain an integrator), not
the last sample, because both loops have a slow near-cancelling pole/zero
pair whose tail is still creeping at the end of any short run; the horizon
is five time constants of the slowest closed-loop pole.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import control as ct
import numba
import numpy as np
from scipy.optimize import brentq, minimize_scalar

from tools.design.discretize import ControllerDesign, centring_design, position_design
from tools.design.models import BELT, BeltGeometry, FactoredTF, actuator_plant, centring_plant_per_rpm
from tools.design.requirements import CENTRING_REQUIREMENTS, POSITION_REQUIREMENTS, LoopRequirements

__all__ = [
    "Loop",
    "LoopMetrics",
    "TimeResponses",
    "LoopResult",
    "RippleResult",
    "DesignResult",
    "StepPrediction",
    "position_loop",
    "centring_loop",
    "analyse_loop",
    "analyse_ripple",
    "run_design",
    "ControllerMatch",
    "controller_match",
    "frequency_response",
    "simulate",
    "predict_step",
    "predict_centring_step",
    "predict_position_step",
]

SETTLING_BAND = 0.05  # 5 % settling
HORIZON_TIME_CONSTANTS = 5.0
OUTPUT_HORIZON_CROSSOVER_PERIODS = 20.0  # controller output peak: 20/omega_c is long enough
CONTINUOUS_STEPS = 50_000  # grid points of a continuous time response
GRID_POINTS_PER_DECADE = 400
# The belt "follows" the false ripple where |T| at its frequency exceeds -20 dB (10 %).
RIPPLE_FOLLOWED_DB = -20.0


@dataclass(frozen=True)
class Loop:
    """One loop: its plant, its controller design and its requirements."""

    requirements: LoopRequirements
    plant: FactoredTF
    design: ControllerDesign

    @property
    def key(self) -> str:
        return self.requirements.key

    @property
    def period_s(self) -> float:
        return self.design.sample_period_s

    def continuous_loop(self) -> ct.StateSpace:
        """L(s) = Gc(s) G(s) as a series of small blocks."""
        return ct.series(self.design.continuous.ss(), self.plant.ss())

    def continuous_loop_tf(self) -> ct.TransferFunction:
        return self.design.continuous.tf() * self.plant.tf()

    def discrete_plant(self) -> ct.StateSpace:
        return ct.c2d(self.plant.ss(), self.period_s, method="zoh")

    def delay(self) -> ct.StateSpace:
        """z^-1: the command computed in scan k reaches the plant in scan k+1."""
        return ct.ss([[0.0]], [[1.0]], [[1.0]], [[0.0]], self.period_s)

    def discrete_loop(self) -> ct.StateSpace:
        return ct.series(self.design.state_space(), self.delay(), self.discrete_plant())

    def loop_system(self, discrete: bool) -> ct.StateSpace:
        return self.discrete_loop() if discrete else self.continuous_loop()

    def evaluate(self, system: ct.StateSpace, omega_rad_s: np.ndarray) -> np.ndarray:
        """Frequency response of `system` at omega [rad/s] (z = exp(j omega T) if discrete)."""
        return frequency_response(system, omega_rad_s)

    def reference_filter(self, discrete: bool) -> ct.StateSpace | None:
        """The controller's reference filter F (None: the reference enters the error as it is)."""
        if self.design.reference_filter is None:
            return None
        return self.design.reference_filter_state_space() if discrete else self.design.reference_filter.ss()

    def filtered(self, system: ct.StateSpace, discrete: bool) -> ct.StateSpace:
        """system driven through the reference filter, where the controller has one."""
        reference = self.reference_filter(discrete)
        return system if reference is None else ct.series(reference, system)

    def output_per_reference(self, discrete: bool) -> ct.StateSpace:
        """Reference -> controller output, F C / (1 + C G) (with the delay in the discrete loop)."""
        if discrete:
            loop = ct.feedback(self.design.state_space(), ct.series(self.delay(), self.discrete_plant()))
        else:
            loop = ct.feedback(self.design.continuous.ss(), self.plant.ss())
        return self.filtered(loop, discrete)


def frequency_response(system: ct.StateSpace, omega_rad_s: np.ndarray) -> np.ndarray:
    """C (x I - A)^-1 B + D at x = j omega (or exp(j omega T)), one batched solve.

    Same value as python-control's `system(x)`, which solves point by point.
    """
    w = np.asarray(omega_rad_s, dtype=float)
    flat = w.reshape(-1)
    x = np.exp(1j * flat * system.dt) if system.isdtime(strict=True) else 1j * flat
    a, b, c, d = (np.asarray(m, dtype=float) for m in (system.A, system.B, system.C, system.D))
    n = a.shape[0]
    if n == 0:
        return np.full(w.shape, d[0, 0], dtype=complex)
    resolvent = x[:, None, None] * np.eye(n)[None, :, :] - a[None, :, :]
    states = np.linalg.solve(resolvent, np.broadcast_to(b.astype(complex), (len(flat), n, 1)))
    values = (c[None, :, :] @ states)[:, 0, 0] + d[0, 0]
    return values.reshape(w.shape)


@numba.njit(cache=False)
def _simulate_kernel(a, b, c, d, u, y):  # pragma: no cover - jitted
    x = np.zeros(a.shape[0])
    for k in range(u.shape[0]):
        y[k] = c @ x + d * u[k]
        x = a @ x + b * u[k]


def simulate(system: ct.StateSpace, u: np.ndarray) -> np.ndarray:
    """Response of a discrete SISO system from rest to the samples u.

    The same recursion as python-control's `forced_response` for a discrete
    system, compiled, because the centring loop needs 2.4e5 samples.
    """
    a = np.ascontiguousarray(system.A, dtype=float)
    b = np.ascontiguousarray(np.asarray(system.B, dtype=float)[:, 0])
    c = np.ascontiguousarray(np.asarray(system.C, dtype=float)[0, :])
    d = float(np.asarray(system.D, dtype=float)[0, 0])
    y = np.empty(len(u))
    _simulate_kernel(a, b, c, d, np.ascontiguousarray(u, dtype=float), y)
    return y


def _sampled(system: ct.StateSpace, dt_s: float) -> ct.StateSpace:
    """A continuous system sampled with a first-order hold: exact for steps and ramps."""
    if system.isdtime(strict=True):
        return system
    return ct.c2d(system, dt_s, method="foh")


def position_loop() -> Loop:
    """Gc_xi with G_HA (one actuator)."""
    return Loop(POSITION_REQUIREMENTS, actuator_plant(), position_design())


def centring_loop() -> Loop:
    """Gc_eta n with Gp/n: the roller speed cancels through the 1/n schedule."""
    return Loop(CENTRING_REQUIREMENTS, centring_plant_per_rpm(), centring_design())


@dataclass(frozen=True)
class LoopMetrics:
    """Figures of one loop (continuous or discrete). None where not defined.

    Frequencies in rad/s, margins in deg and dB, times in s, errors in mm,
    controller output per mm of reference step in the controller's unit per mm.
    """

    stable: bool
    crossover_rad_s: float | None
    phase_margin_deg: float | None
    gain_margin_db: float | None
    phase_crossover_rad_s: float | None
    peak_sensitivity_db: float
    peak_sensitivity_rad_s: float
    peak_complementary_sensitivity_db: float
    peak_complementary_sensitivity_rad_s: float
    bandwidth_3db_rad_s: float | None
    overshoot_pct: float | None
    peak_time_s: float | None
    settling_time_5pct_s: float | None
    ramp_error_peak_mm: float | None
    ramp_error_final_mm: float | None
    output_peak_per_mm_step: float | None
    slowest_closed_loop_time_constant_s: float


@dataclass(frozen=True)
class TimeResponses:
    """Time responses for the plots: unit step and ramp of the reference."""

    time_s: np.ndarray
    step_output: np.ndarray  # per unit step [-]
    ramp_error_mm: np.ndarray  # at the requirement's ramp rate


@dataclass(frozen=True)
class LoopResult:
    """Both analyses of one loop, with the frequency data the plots draw."""

    loop: Loop
    continuous: LoopMetrics
    discrete: LoopMetrics
    omega_rad_s: np.ndarray
    continuous_response: np.ndarray  # L(j omega)
    discrete_omega_rad_s: np.ndarray
    discrete_response: np.ndarray  # L(exp(j omega T))
    continuous_time: TimeResponses | None
    discrete_time: TimeResponses | None


@dataclass(frozen=True)
class RippleResult:
    """The belt ripple seen by the centring loop over the speed range.

    The loop itself does not depend on n (1/n schedule), but the ripple's
    frequency does (once per belt revolution) and so does the controller
    gain in mm/mm (its high-frequency gain over n).
    """

    speed_km_h: np.ndarray
    roller_speed_rpm: np.ndarray
    frequency_hz: np.ndarray
    sensitivity_db: np.ndarray  # |S| at the ripple frequency, discrete loop
    complementary_db: np.ndarray  # |T|: how much the belt moves to follow the false ripple
    dxi_ref_amplitude_mm: np.ndarray  # dxi_ref ripple for the brief's ripple amplitude
    scheduled_gain_1_rpm: np.ndarray  # 1/n
    geometry: BeltGeometry = field(default=BELT)

    def summary(self) -> dict[str, float | None]:
        """Figures for the report and the JSON, units in the keys."""
        g = self.geometry
        i = int(np.argmin(np.abs(self.speed_km_h - g.max_speed_km_h)))
        i_peak = int(np.argmax(self.sensitivity_db))
        followed = self.complementary_db > RIPPLE_FOLLOWED_DB
        return {
            "ripple_amplitude_mm": g.ripple_amplitude_mm,
            "ripple_max_speed_km_h": float(self.speed_km_h[i]),
            "ripple_frequency_at_max_speed_hz": float(self.frequency_hz[i]),
            "ripple_sensitivity_at_max_speed_db": float(self.sensitivity_db[i]),
            "ripple_complementary_sensitivity_at_max_speed_db": float(self.complementary_db[i]),
            "ripple_dxi_ref_amplitude_at_max_speed_mm": float(self.dxi_ref_amplitude_mm[i]),
            "ripple_sensitivity_peak_db": float(self.sensitivity_db[i_peak]),
            "ripple_sensitivity_peak_speed_km_h": float(self.speed_km_h[i_peak]),
            "ripple_followed_below_km_h": float(self.speed_km_h[followed][-1]) if np.any(followed) else None,
        }


@dataclass(frozen=True)
class DesignResult:
    position: LoopResult
    centering: LoopResult
    ripple: RippleResult

    @property
    def loops(self) -> tuple[LoopResult, LoopResult]:
        return (self.position, self.centering)


def _frequency_grid(omega_low: float, omega_high: float) -> np.ndarray:
    decades = math.log10(omega_high / omega_low)
    return np.logspace(math.log10(omega_low), math.log10(omega_high), int(decades * GRID_POINTS_PER_DECADE) + 1)


def _refine_root(fun, w: np.ndarray, i: int) -> float:
    """Root of fun(omega) between grid points i and i+1, solved in log(omega)."""
    return math.exp(brentq(lambda lw: fun(math.exp(lw)), math.log(w[i]), math.log(w[i + 1]), xtol=1e-12))


def _margins(evaluate, w: np.ndarray) -> tuple[float | None, float | None, float | None, float | None]:
    """(crossover, phase margin, gain margin, phase crossover); the most critical of each."""
    values = evaluate(w)
    log_mag = np.log(np.abs(values))
    crossover, phase_margin = None, None
    for i in np.nonzero(np.sign(log_mag[:-1]) != np.sign(log_mag[1:]))[0]:
        wc = _refine_root(lambda x: float(np.log(np.abs(evaluate(np.array([x]))[0]))), w, i)
        pm = 180.0 + math.degrees(np.angle(evaluate(np.array([wc]))[0]))
        pm = (pm + 180.0) % 360.0 - 180.0
        if phase_margin is None or pm < phase_margin:
            crossover, phase_margin = wc, pm
    # Phase crossover: L crosses the negative real axis (Im changes sign while Re < 0).
    sin_phase = values.imag / np.abs(values)
    phase_crossover, gain_margin = None, None
    for i in np.nonzero(np.sign(sin_phase[:-1]) != np.sign(sin_phase[1:]))[0]:
        if values[i].real >= 0.0 and values[i + 1].real >= 0.0:
            continue
        wp = _refine_root(lambda x: float(np.sin(np.angle(evaluate(np.array([x]))[0]))), w, i)
        value = evaluate(np.array([wp]))[0]
        if value.real >= 0.0:
            continue
        gm = -20.0 * math.log10(abs(value))
        if gain_margin is None or gm < gain_margin:
            phase_crossover, gain_margin = wp, gm
    return crossover, phase_margin, gain_margin, phase_crossover


def _peak(evaluate_mag, w: np.ndarray) -> tuple[float, float]:
    """Largest |H| [dB] and its frequency, refined between the neighbours of the grid maximum."""
    mags = evaluate_mag(w)
    i = int(np.argmax(mags))
    lo, hi = w[max(i - 1, 0)], w[min(i + 1, len(w) - 1)]
    if hi > lo:
        res = minimize_scalar(
            lambda lw: -float(evaluate_mag(np.array([math.exp(lw)]))[0]),
            bounds=(math.log(lo), math.log(hi)),
            method="bounded",
            options={"xatol": 1e-10},
        )
        if -res.fun > mags[i]:
            return 20.0 * math.log10(-res.fun), math.exp(res.x)
    return 20.0 * math.log10(mags[i]), float(w[i])


def _bandwidth(evaluate_t, w: np.ndarray) -> float | None:
    """First frequency where |T| falls below -3 dB."""
    below = np.nonzero(np.abs(evaluate_t(w)) < 10.0 ** (-3.0 / 20.0))[0]
    if len(below) == 0 or below[0] == 0:
        return None
    i = int(below[0]) - 1
    target = 10.0 ** (-3.0 / 20.0)
    return _refine_root(lambda x: float(np.abs(evaluate_t(np.array([x]))[0]) - target), w, i)


def _slowest_time_constant(system: ct.StateSpace) -> tuple[bool, float]:
    poles = system.poles()
    if system.isdtime(strict=True):
        stable = bool(np.all(np.abs(poles) < 1.0))
        rates = -np.log(np.abs(poles[np.abs(poles) > 0.0])) / system.dt
    else:
        stable = bool(np.all(poles.real < 0.0))
        rates = -poles.real
    return stable, float(1.0 / np.min(rates)) if stable else math.inf


def _time_grid(horizon_s: float, discrete: bool, period_s: float) -> np.ndarray:
    if discrete:
        return np.arange(int(math.ceil(horizon_s / period_s)) + 1) * period_s
    return np.linspace(0.0, horizon_s, CONTINUOUS_STEPS + 1)


def _step_metrics(t: np.ndarray, y: np.ndarray) -> tuple[float, float, float]:
    """(overshoot %, peak time s, 5 % settling time s) against the final value 1."""
    i_peak = int(np.argmax(y))
    outside = np.nonzero(np.abs(y - 1.0) > SETTLING_BAND)[0]
    settling = float(t[outside[-1] + 1]) if len(outside) else 0.0
    if len(outside) and outside[-1] + 1 >= len(t):
        raise ArithmeticError("step response has not settled within the horizon")
    return max(0.0, (float(y[i_peak]) - 1.0) * 100.0), float(t[i_peak]), settling


def _time_analysis(loop: Loop, discrete: bool, horizon_s: float, crossover_rad_s: float | None):
    system = loop.loop_system(discrete)
    closed = loop.filtered(ct.feedback(system, 1), discrete)  # reference -> output
    t = _time_grid(horizon_s, discrete, loop.period_s)
    sampled = _sampled(closed, float(t[1] - t[0]))
    y = simulate(sampled, np.ones_like(t))
    ramp = loop.requirements.ramp_rate_mm_s * t
    ramp_error = ramp - simulate(sampled, ramp)
    overshoot, peak_time, settling = _step_metrics(t, y)
    output_peak = None
    if crossover_rad_s:
        horizon_u = min(horizon_s, OUTPUT_HORIZON_CROSSOVER_PERIODS / crossover_rad_s)
        tu = _time_grid(horizon_u, discrete, loop.period_s)
        output = _sampled(loop.output_per_reference(discrete), float(tu[1] - tu[0]))
        output_peak = float(np.max(np.abs(simulate(output, np.ones_like(tu)))))
    metrics = dict(
        overshoot_pct=overshoot,
        peak_time_s=peak_time,
        settling_time_5pct_s=settling,
        ramp_error_peak_mm=float(np.max(np.abs(ramp_error))),
        ramp_error_final_mm=float(ramp_error[-1]),
        output_peak_per_mm_step=output_peak,
    )
    return metrics, TimeResponses(t, y, ramp_error)


def _analyse(loop: Loop, discrete: bool, w: np.ndarray, horizon_s: float | None, with_time: bool):
    system = loop.loop_system(discrete)

    def evaluate(x: np.ndarray) -> np.ndarray:
        return loop.evaluate(system, x)

    crossover, pm, gm, wp = _margins(evaluate, w)
    s_db, s_w = _peak(lambda x: np.abs(1.0 / (1.0 + evaluate(x))), w)
    t_db, t_w = _peak(lambda x: np.abs(evaluate(x) / (1.0 + evaluate(x))), w)
    bandwidth = _bandwidth(lambda x: evaluate(x) / (1.0 + evaluate(x)), w)
    stable, tau = _slowest_time_constant(loop.filtered(ct.feedback(system, 1), discrete))
    time_metrics: dict[str, float | None] = dict.fromkeys(
        (
            "overshoot_pct",
            "peak_time_s",
            "settling_time_5pct_s",
            "ramp_error_peak_mm",
            "ramp_error_final_mm",
            "output_peak_per_mm_step",
        )
    )
    responses = None
    if stable and with_time:
        horizon = horizon_s if horizon_s is not None else HORIZON_TIME_CONSTANTS * tau
        time_metrics, responses = _time_analysis(loop, discrete, horizon, crossover)
    metrics = LoopMetrics(
        stable=stable,
        crossover_rad_s=crossover,
        phase_margin_deg=pm,
        gain_margin_db=gm,
        phase_crossover_rad_s=wp,
        peak_sensitivity_db=s_db,
        peak_sensitivity_rad_s=s_w,
        peak_complementary_sensitivity_db=t_db,
        peak_complementary_sensitivity_rad_s=t_w,
        bandwidth_3db_rad_s=bandwidth,
        slowest_closed_loop_time_constant_s=tau,
        **time_metrics,
    )
    return metrics, evaluate(w), responses, tau


def _grids(loop: Loop) -> tuple[np.ndarray, np.ndarray]:
    """Continuous grid over 6 decades around the crossover region, discrete up to Nyquist."""
    nyquist = math.pi / loop.period_s
    poles = np.abs(np.concatenate([loop.plant.poles_rad_s, loop.design.continuous.poles_rad_s]))
    zeros = np.abs(np.concatenate([loop.plant.zeros_rad_s, loop.design.continuous.zeros_rad_s]))
    corners = np.concatenate([poles[poles > 0.0], zeros[zeros > 0.0]])
    low = 0.01 * float(np.min(corners))
    high = 100.0 * float(np.max(corners))
    return _frequency_grid(low, high), _frequency_grid(low, 0.999 * nyquist)


def analyse_loop(loop: Loop, with_time: bool = True) -> LoopResult:
    """Margins, peaks and time metrics of one loop, continuous and discrete."""
    w_c, w_d = _grids(loop)
    cont, cont_l, cont_t, tau = _analyse(loop, False, w_c, None, with_time)
    # The same horizon for both, so the discrete run sees the same tail.
    horizon = HORIZON_TIME_CONSTANTS * tau if math.isfinite(tau) else None
    disc, disc_l, disc_t, _ = _analyse(loop, True, w_d, horizon, with_time)
    return LoopResult(loop, cont, disc, w_c, cont_l, w_d, disc_l, cont_t, disc_t)


def analyse_ripple(centring: Loop, geometry: BeltGeometry = BELT, points: int = 600) -> RippleResult:
    """|S|, |T| and the dxi_ref ripple at the belt-ripple frequency over 0..max speed."""
    speed = np.linspace(geometry.max_speed_km_h / points, geometry.max_speed_km_h, points)  # 0 excluded: no ripple
    n = geometry.roller_speed_rpm(speed)
    f = geometry.ripple_frequency_hz(speed)
    w = 2.0 * math.pi * f
    loop = centring.evaluate(centring.discrete_loop(), w)
    sensitivity = 1.0 / (1.0 + loop)
    controller = centring.design.frequency_response(w)  # mm per mm/rpm
    return RippleResult(
        speed_km_h=speed,
        roller_speed_rpm=n,
        frequency_hz=f,
        sensitivity_db=20.0 * np.log10(np.abs(sensitivity)),
        complementary_db=20.0 * np.log10(np.abs(loop * sensitivity)),
        dxi_ref_amplitude_mm=np.abs(controller * sensitivity) / n * geometry.ripple_amplitude_mm,
        scheduled_gain_1_rpm=1.0 / n,
        geometry=geometry,
    )


@dataclass(frozen=True)
class ControllerMatch:
    """Largest deviation of the discrete realization from the continuous controller over a band."""

    band_low_hz: float
    band_high_hz: float
    max_gain_error_db: float
    max_phase_error_deg: float


def controller_match(
    design: ControllerDesign, requirements: LoopRequirements, points: int = 400
) -> ControllerMatch:
    """Exact response of the realization (rounded coefficients) vs Gc(s), over the loop's band."""
    f = np.logspace(math.log10(requirements.band_low_hz), math.log10(requirements.band_high_hz), points)
    w = 2.0 * math.pi * f
    ratio = design.frequency_response(w) / design.continuous(1j * w)
    return ControllerMatch(
        requirements.band_low_hz,
        requirements.band_high_hz,
        float(np.max(np.abs(20.0 * np.log10(np.abs(ratio))))),
        float(np.max(np.abs(np.degrees(np.angle(ratio))))),
    )


def run_design(with_time: bool = True) -> DesignResult:
    """The whole design: both loops and the ripple study."""
    position = analyse_loop(position_loop(), with_time)
    centring = analyse_loop(centring_loop(), with_time)
    return DesignResult(position, centring, analyse_ripple(centring.loop))


@dataclass(frozen=True)
class StepPrediction:
    """The design's linear prediction of a closed-loop reference step, per unit step.

    time_s and response are the normalised step response (final value 1);
    a test of the closed loop in simulation compares its own step with these
    figures (overshoot_pct, settling_time_5pct_s).
    """

    loop: str
    discrete: bool
    overshoot_pct: float
    peak_time_s: float
    settling_time_5pct_s: float
    time_s: np.ndarray
    response: np.ndarray


def predict_step(loop: Loop, discrete: bool = True) -> StepPrediction:
    """Linear step prediction of one loop (discrete: at the task period with the delay)."""
    continuous_tau = _slowest_time_constant(loop.filtered(ct.feedback(loop.continuous_loop(), 1), False))[1]
    if not math.isfinite(continuous_tau):
        raise ArithmeticError(f"{loop.key} loop is unstable: no step prediction")
    metrics, responses = _time_analysis(loop, discrete, HORIZON_TIME_CONSTANTS * continuous_tau, None)
    return StepPrediction(
        loop.key,
        discrete,
        metrics["overshoot_pct"],
        metrics["peak_time_s"],
        metrics["settling_time_5pct_s"],
        responses.time_s,
        responses.step_output,
    )


def predict_centring_step(discrete: bool = True) -> StepPrediction:
    """Centring step of eta (any size inside the +-4 mm linear range, any speed above the bound)."""
    return predict_step(centring_loop(), discrete)


def predict_position_step(discrete: bool = True) -> StepPrediction:
    """Position step of one actuator (linear while the command stays inside +-30 %)."""
    return predict_step(position_loop(), discrete)
