"""The design report: JSON figures, PNG plots and a Markdown page that shows them.

`design_json(result)` is the machine-readable summary (units in every key);
`write_report(result, folder)` writes design.md, design.json and the PNGs.
Plots use matplotlib's Agg backend (no display needed).
"""
from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from tools.design.analysis import (  # noqa: E402
    DesignResult,
    LoopMetrics,
    LoopResult,
    controller_match,
)
from tools.design.emit_st import st_literal  # noqa: E402
from tools.design.models import BELT  # noqa: E402
from tools.design.requirements import prototype_peak_db  # noqa: E402

__all__ = ["design_json", "write_report", "summary_text", "PLOT_FILES"]

PLOT_FILES = {
    "nichols": "nichols.png",
    "bode_position": "bode_position.png",
    "bode_centering": "bode_centering.png",
    "steps": "steps.png",
    "ripple": "centring_ripple.png",
    "schedule": "gain_schedule.png",
}
RIPPLE_TABLE_SPEEDS_KM_H = (10.0, 30.0, 60.0, 90.0, 120.0, 150.0)
M_GRID_DB = (1.0, 3.0, 6.0)


# ---------------------------------------------------------------- JSON

_METRIC_KEYS = (
    "crossover_rad_s",
    "phase_margin_deg",
    "gain_margin_db",
    "phase_crossover_rad_s",
    "peak_sensitivity_db",
    "peak_sensitivity_rad_s",
    "peak_complementary_sensitivity_db",
    "peak_complementary_sensitivity_rad_s",
    "bandwidth_3db_rad_s",
    "overshoot_pct",
    "peak_time_s",
    "settling_time_5pct_s",
    "ramp_error_peak_mm",
    "ramp_error_final_mm",
    "slowest_closed_loop_time_constant_s",
)


def _output_figures(lr: LoopResult, metrics: LoopMetrics) -> dict[str, float | None]:
    """The controller output per mm of reference step, in the FB's terms."""
    peak = metrics.output_peak_per_mm_step
    limit = lr.loop.requirements.output_limit
    if peak is None:
        return {}
    if lr.loop.key == "position":
        return {"command_peak_pct_per_mm_step": peak, "largest_linear_step_mm": limit / peak}
    n_max = float(BELT.roller_speed_rpm(BELT.max_speed_km_h))
    per_mm = peak / n_max
    return {"dxi_ref_peak_mm_per_mm_step_at_max_speed": per_mm, "largest_linear_step_at_max_speed_mm": limit / per_mm}


def _metrics_dict(lr: LoopResult, metrics: LoopMetrics, prefix: str) -> dict[str, Any]:
    out: dict[str, Any] = {f"{prefix}closed_loop_stable": metrics.stable}
    for key in _METRIC_KEYS:
        out[prefix + key] = getattr(metrics, key)
    for key, value in _output_figures(lr, metrics).items():
        out[prefix + key] = value
    return out


def _loop_json(lr: LoopResult) -> dict[str, Any]:
    loop, req, design = lr.loop, lr.loop.requirements, lr.loop.design
    match = controller_match(design, req)
    horizon = lr.discrete_time.time_s[-1] if lr.discrete_time is not None else None
    out: dict[str, Any] = {
        "plant": f"{loop.plant.name}(s) = {loop.plant.describe()}",
        "controller": f"{design.continuous.name}(s) = {design.continuous.describe()}",
        "sample_period_s": design.sample_period_s,
        "requirement_overshoot_max_pct": req.overshoot_max_pct,
        "requirement_settling_time_5pct_target_s": req.settling_time_5pct_target_s,
        "overshoot_m_contour_db": prototype_peak_db(req.overshoot_max_pct),
        "ramp_rate_mm_s": req.ramp_rate_mm_s,
        "time_horizon_s": float(horizon) if horizon is not None else None,
    }
    out.update(_metrics_dict(lr, lr.continuous, ""))
    out.update(_metrics_dict(lr, lr.discrete, "discrete_"))
    out.update(
        {
            "discretisation_band_low_hz": match.band_low_hz,
            "discretisation_band_high_hz": match.band_high_hz,
            "discretisation_max_gain_error_db": match.max_gain_error_db,
            "discretisation_max_phase_error_deg": match.max_phase_error_deg,
            "st_type": design.st_type,
            "st_precision": design.precision,
            "coefficients": [
                {"field": f.name, "type": design.precision, "value": f.value, "unit": f.unit} for f in design.fields
            ],
        }
    )
    return out


def design_json(result: DesignResult) -> dict[str, Any]:
    """The design's figures, per loop (`position`, `centering`), units in the keys."""
    centering = _loop_json(result.centering)
    centering.update(result.ripple.summary())
    return {
        "generated_by": "ttb design",
        "task_period_s": result.position.loop.period_s,
        "position": _loop_json(result.position),
        "centering": centering,
    }


def _clean(value: Any) -> Any:
    """JSON has no inf/nan: write them as null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_clean(v) for v in value]
    return value


def json_text(result: DesignResult) -> str:
    return json.dumps(_clean(design_json(result)), indent=2) + "\n"


# ---------------------------------------------------------------- plots

def _phase_deg(values: np.ndarray, anchor: int) -> np.ndarray:
    """Unwrapped phase [deg], shifted by whole turns so the anchor sample lies in (-360, 0]."""
    phase = np.degrees(np.unwrap(np.angle(values)))
    return phase - 360.0 * math.ceil(phase[anchor] / 360.0)


def _anchor(w: np.ndarray, metrics: LoopMetrics) -> int:
    wc = metrics.crossover_rad_s or float(np.sqrt(w[0] * w[-1]))
    return int(np.argmin(np.abs(np.log(w / wc))))


def _m_contour(m_db: float, points: int = 1001) -> tuple[np.ndarray, np.ndarray]:
    """Nichols coordinates (phase deg, gain dB) of the contour |L/(1+L)| = M >= 1.

    Solved for |L| at each phase phi = -180 deg + delta: with c = cos(delta),
    (M^2 - 1) |L|^2 - 2 M^2 c |L| + M^2 = 0, real for c >= sqrt(1 - 1/M^2);
    the two roots are the contour's lower and upper branches (for M = 1 the
    single root 1/(2c) of the line Re L = -1/2). Sampling by phase keeps the
    huge circles of M near 1 smooth near the critical point.
    """
    m2 = (10.0 ** (m_db / 20.0)) ** 2
    if m2 - 1.0 <= 1e-12:
        delta = np.linspace(-1.0, 1.0, points) * math.radians(89.9)
        return np.degrees(delta) - 180.0, 20.0 * np.log10(1.0 / (2.0 * np.cos(delta)))
    delta_max = math.acos(math.sqrt(1.0 - 1.0 / m2))
    delta = np.sin(np.linspace(-math.pi / 2, math.pi / 2, points)) * delta_max  # dense near the ends
    c = np.cos(delta)
    root = np.sqrt(np.maximum(m2 * m2 * c * c - m2 * (m2 - 1.0), 0.0))
    lower = (m2 * c - root) / (m2 - 1.0)
    upper = (m2 * c + root) / (m2 - 1.0)
    phase = np.degrees(np.concatenate([delta, delta[::-1]])) - 180.0
    return phase, 20.0 * np.log10(np.concatenate([lower, upper[::-1]]))


def _plot_nichols(result: DesignResult, path: Path) -> None:
    fig, axes = plt.subplots(1, 2, figsize=(12, 5.5))
    for ax, lr in zip(axes, result.loops):
        req = lr.loop.requirements
        m_req = prototype_peak_db(req.overshoot_max_pct)
        for m_db in M_GRID_DB:
            ph, g = _m_contour(m_db)
            ax.plot(ph, g, color="0.8", lw=0.8)
            ax.annotate(f"{m_db:g} dB", (ph[np.argmax(g)], np.max(g)), color="0.6", fontsize=7)
        ph, g = _m_contour(m_req)
        ax.plot(ph, g, color="tab:red", lw=1.4, label=f"M = {m_req:.2f} dB (overshoot < {req.overshoot_max_pct:g} %)")
        m_meas = lr.discrete.peak_complementary_sensitivity_db
        ph, g = _m_contour(m_meas)
        ax.plot(ph, g, color="tab:orange", lw=1.0, ls=":", label=f"M = {m_meas:.2f} dB (peak |T|, discrete)")
        for w, values, metrics, style, name in (
            (lr.omega_rad_s, lr.continuous_response, lr.continuous, "-", "continuous"),
            (lr.discrete_omega_rad_s, lr.discrete_response, lr.discrete, "--", "discrete, ZOH + z^-1"),
        ):
            phase = _phase_deg(values, _anchor(w, metrics))
            ax.plot(phase, 20.0 * np.log10(np.abs(values)), style, color="tab:blue", label=f"L {name}")
        ax.plot([-180.0], [0.0], "k+", ms=10)
        ax.set_xlim(-300.0, -60.0)
        ax.set_ylim(-40.0, 40.0)
        ax.set_xlabel("phase of L [deg]")
        ax.set_ylabel("|L| [dB]")
        ax.set_title(req.title, fontsize=10)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _plot_bode(lr: LoopResult, path: Path) -> None:
    fig, (ax_mag, ax_ph) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for w, values, metrics, style, name in (
        (lr.omega_rad_s, lr.continuous_response, lr.continuous, "-", "continuous"),
        (lr.discrete_omega_rad_s, lr.discrete_response, lr.discrete, "--", "discrete"),
    ):
        s = 1.0 / (1.0 + values)
        ax_mag.semilogx(w, 20 * np.log10(np.abs(values)), style, color="tab:blue", label=f"|L| {name}")
        ax_mag.semilogx(w, 20 * np.log10(np.abs(s)), style, color="tab:red", label=f"|S| {name}")
        ax_mag.semilogx(w, 20 * np.log10(np.abs(values * s)), style, color="tab:green", label=f"|T| {name}")
        ax_ph.semilogx(w, _phase_deg(values, _anchor(w, metrics)), style, color="tab:blue", label=f"L {name}")
    if lr.discrete.crossover_rad_s:
        for ax in (ax_mag, ax_ph):
            ax.axvline(lr.discrete.crossover_rad_s, color="0.5", lw=0.8, ls=":")
    ax_ph.axhline(-180.0, color="k", lw=0.8)
    ax_mag.set_ylim(-80.0, 80.0)
    ax_mag.set_ylabel("magnitude [dB]")
    ax_ph.set_ylabel("phase of L [deg]")
    ax_ph.set_ylim(-360.0, 0.0)
    ax_ph.set_xlabel("frequency [rad/s]")
    nyquist = math.pi / lr.loop.period_s
    ax_mag.set_title(f"{lr.loop.requirements.title} (Nyquist {nyquist:.0f} rad/s)", fontsize=10)
    for ax in (ax_mag, ax_ph):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _plot_steps(result: DesignResult, path: Path) -> None:
    fig, axes = plt.subplots(2, 2, figsize=(12, 7.5))
    for col, lr in enumerate(result.loops):
        req = lr.loop.requirements
        settle = lr.discrete.settling_time_5pct_s or 1.0
        peak = lr.discrete.peak_time_s or 1.0
        shown = max(4.0 * settle, 2.0 * peak)
        ax_step, ax_ramp = axes[0, col], axes[1, col]
        for responses, style, name in ((lr.continuous_time, "-", "continuous"), (lr.discrete_time, "--", "discrete")):
            if responses is None:
                continue
            keep = responses.time_s <= shown
            ax_step.plot(responses.time_s[keep], responses.step_output[keep], style, label=name)
            ax_ramp.plot(responses.time_s[keep], responses.ramp_error_mm[keep], style, label=name)
        for level in (1.0 - 0.05, 1.0 + 0.05):
            ax_step.axhline(level, color="0.6", lw=0.8, ls=":")
        ax_step.axhline(1.0 + req.overshoot_max_pct / 100.0, color="tab:red", lw=0.8, label="overshoot limit")
        ax_step.axvline(req.settling_time_5pct_target_s, color="tab:purple", lw=0.8, ls="--", label="settling target")
        ax_step.set_title(f"{req.title}: unit step", fontsize=9)
        ax_step.set_ylabel("output / step [-]")
        ax_ramp.set_title(f"ramp error at {req.ramp_rate_mm_s:g} mm/s", fontsize=9)
        ax_ramp.set_ylabel("error [mm]")
        ax_ramp.set_xlabel("time [s]")
        for ax in (ax_step, ax_ramp):
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _plot_ripple(result: DesignResult, path: Path) -> None:
    r = result.ripple
    fig, (ax_db, ax_mm) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    ax_db.plot(r.speed_km_h, r.sensitivity_db, label="|S| at the ripple frequency (ripple in the error)")
    ax_db.plot(r.speed_km_h, r.complementary_db, label="|T| at the ripple frequency (belt follows the false ripple)")
    ax_db.axhline(0.0, color="k", lw=0.8)
    ax_db.set_ylabel("[dB]")
    ax_db.set_ylim(-80.0, 5.0)
    km_h_per_hz = 3.6 * BELT.belt_length_m
    top = ax_db.secondary_xaxis(
        "top", functions=(lambda v: np.asarray(v) / km_h_per_hz, lambda f: np.asarray(f) * km_h_per_hz)
    )
    top.set_xlabel("ripple frequency [Hz]")
    ax_mm.semilogy(r.speed_km_h, r.dxi_ref_amplitude_mm, color="tab:green")
    ax_mm.set_ylabel(f"dxi_ref ripple [mm] for {BELT.ripple_amplitude_mm:g} mm")
    ax_mm.set_xlabel("belt speed [km/h]")
    ax_mm.set_xlim(0.0, BELT.max_speed_km_h)
    ax_db.set_title("Centring loop and the once-per-revolution belt ripple (discrete loop)", fontsize=10)
    for ax in (ax_db, ax_mm):
        ax.grid(True, which="both", alpha=0.3)
    ax_db.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _plot_schedule(result: DesignResult, path: Path) -> None:
    r = result.ripple
    lr = result.centering
    wc = lr.discrete.crossover_rad_s or 1.0
    gain_at_wc = abs(complex(lr.loop.design.frequency_response(np.array([wc]))[0]))
    fig, (ax_n, ax_g) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    ax_n.semilogy(r.speed_km_h, r.scheduled_gain_1_rpm)
    ax_n.set_ylabel("schedule 1/n [1/rpm]")
    ax_g.semilogy(r.speed_km_h, gain_at_wc * r.scheduled_gain_1_rpm, color="tab:orange")
    ax_g.set_ylabel(f"|Gc_eta| at {wc:.2f} rad/s [mm/mm]")
    ax_g.set_xlabel("belt speed [km/h]")
    ax_g.set_xlim(0.0, BELT.max_speed_km_h)
    ax_n.set_title(
        "Centring gain schedule: Gc_eta = Gc(n = 1 rpm) / n keeps the loop gain, hence the margins, "
        "independent of speed\n(the FB bounds n from below; the curves stop meaning anything below that bound)",
        fontsize=9,
    )
    for ax in (ax_n, ax_g):
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ---------------------------------------------------------------- Markdown

def _fmt(value: float | None, digits: int = 4) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "-"
    return f"{value:.{digits}g}"


def _metrics_table(lr: LoopResult) -> list[str]:
    c, d, req = lr.continuous, lr.discrete, lr.loop.requirements
    rows = [
        ("closed loop stable", str(c.stable), str(d.stable), "yes"),
        ("crossover [rad/s]", _fmt(c.crossover_rad_s), _fmt(d.crossover_rad_s), ""),
        ("phase margin [deg]", _fmt(c.phase_margin_deg), _fmt(d.phase_margin_deg), ""),
        ("gain margin [dB]", _fmt(c.gain_margin_db), _fmt(d.gain_margin_db), ""),
        ("phase crossover [rad/s]", _fmt(c.phase_crossover_rad_s), _fmt(d.phase_crossover_rad_s), ""),
        ("peak abs(S) [dB]", _fmt(c.peak_sensitivity_db), _fmt(d.peak_sensitivity_db), ""),
        ("peak abs(T) [dB]", _fmt(c.peak_complementary_sensitivity_db), _fmt(d.peak_complementary_sensitivity_db), ""),
        ("-3 dB bandwidth of T [rad/s]", _fmt(c.bandwidth_3db_rad_s), _fmt(d.bandwidth_3db_rad_s), ""),
        ("step overshoot [%]", _fmt(c.overshoot_pct), _fmt(d.overshoot_pct), f"< {req.overshoot_max_pct:g}"),
        ("5 % settling time [s]", _fmt(c.settling_time_5pct_s), _fmt(d.settling_time_5pct_s),
         f"about {req.settling_time_5pct_target_s:g}"),
        (f"ramp error, peak [mm] at {req.ramp_rate_mm_s:g} mm/s", _fmt(c.ramp_error_peak_mm),
         _fmt(d.ramp_error_peak_mm), ""),
        ("ramp error at the horizon [mm]", _fmt(c.ramp_error_final_mm), _fmt(d.ramp_error_final_mm),
         _ramp_expectation(lr.loop)),
        ("slowest closed-loop time constant [s]", _fmt(c.slowest_closed_loop_time_constant_s),
         _fmt(d.slowest_closed_loop_time_constant_s), ""),
    ]
    for key, value in _output_figures(lr, d).items():
        cont = _output_figures(lr, c).get(key)
        rows.append((key.replace("_", " "), _fmt(cont), _fmt(value), ""))
    lines = ["| figure | continuous | discrete (1 ms, ZOH + z^-1) | requirement |", "|---|---|---|---|"]
    lines += [f"| {a} | {b} | {cc} | {dd} |" for a, b, cc, dd in rows]
    return lines


def _verdict(lr: LoopResult) -> str:
    d, req = lr.discrete, lr.loop.requirements
    if not d.stable or d.overshoot_pct is None:
        return "**The discrete loop is unstable.**"
    ok = d.overshoot_pct < req.overshoot_max_pct
    ratio = (d.settling_time_5pct_s or 0.0) / req.settling_time_5pct_target_s
    return (
        f"Overshoot requirement {'met' if ok else '**not met**'} by the discrete loop "
        f"({d.overshoot_pct:.2f} % against < {req.overshoot_max_pct:g} %); its 5 % settling time is "
        f"{ratio:.2f} times the brief's target of about {req.settling_time_5pct_target_s:g} s."
    )


def _coefficient_table(lr: LoopResult) -> list[str]:
    design = lr.loop.design
    match = controller_match(design, lr.loop.requirements)
    lines = [
        f"`{design.st_type}` ({design.precision}), plc/DUTs/{design.st_type}.st:",
        "",
        "| field | value | unit | meaning |",
        "|---|---|---|---|",
    ]
    lines += [f"| {f.name} | {st_literal(f.value, design.precision)} | {f.unit} | {f.meaning} |" for f in design.fields]
    lines += [
        "",
        "Discrete realization against the continuous controller over "
        f"{match.band_low_hz:g}..{match.band_high_hz:g} Hz: "
        f"largest deviation {match.max_gain_error_db:.3g} dB and {match.max_phase_error_deg:.3g} deg "
        f"(allowed {lr.loop.requirements.match_gain_db:g} dB, {lr.loop.requirements.match_phase_deg:g} deg).",
    ]
    return lines


def _ripple_table(result: DesignResult) -> list[str]:
    r = result.ripple
    lines = [
        "| belt speed [km/h] | roller [rpm] | ripple [Hz] | abs(S) [dB] | abs(T) [dB] | dxi_ref ripple [mm] |",
        "|---|---|---|---|---|---|",
    ]
    for v in RIPPLE_TABLE_SPEEDS_KM_H:
        i = int(np.argmin(np.abs(r.speed_km_h - v)))
        lines.append(
            f"| {r.speed_km_h[i]:.0f} | {r.roller_speed_rpm[i]:.1f} | {r.frequency_hz[i]:.3g} | "
            f"{r.sensitivity_db[i]:.3g} | {r.complementary_db[i]:.3g} | {r.dxi_ref_amplitude_mm[i]:.3g} |"
        )
    return lines


def _ramp_expectation(loop) -> str:
    """A type-2 loop follows a ramp with no error; a reference filter c / (s + c) lags it by rate / c."""
    reference = loop.design.reference_filter
    if reference is None:
        return "0 (type 2)"
    (corner,) = -reference.poles_rad_s.real
    return f"{loop.requirements.ramp_rate_mm_s / corner:g} (type 2 behind the reference filter: rate / c)"


def report_markdown(result: DesignResult) -> str:
    p, c = result.position, result.centering
    ripple = result.ripple.summary()
    lines = [
        "# Controller design report (`ttb design`)",
        "",
        "Generated from the models in tools/design/models.py (the brief's section 4; the centring controller",
        "is the application's, docs/design.md). Continuous figures use the continuous controllers; discrete",
        "figures use the realization the ST runs (coefficients as stored),",
        "the plant sampled with a zero-order hold at the task period and one sample of computation delay.",
        "Step metrics are against the final value 1 over five slowest closed-loop time constants.",
        "",
    ]
    for lr, plot in ((p, "bode_position"), (c, "bode_centering")):
        loop = lr.loop
        lines += [
            f"## {loop.requirements.title}",
            "",
            f"- plant: `{loop.plant.name}(s) = {loop.plant.describe()}`",
            f"- controller: `{loop.design.continuous.name}(s) = {loop.design.continuous.describe()}`",
        ]
        if loop.design.reference_filter is not None:
            reference = loop.design.reference_filter
            lines.append(f"- reference filter (the step figures go through it): "
                         f"`{reference.name}(s) = {reference.describe()}`")
        lines += [
            "",
        ]
        lines += _metrics_table(lr)
        lines += ["", _verdict(lr), ""]
        lines += _coefficient_table(lr)
        lines += ["", f"![Bode of L, S and T]({PLOT_FILES[plot]})", ""]
    lines += [
        "## Nichols charts",
        "",
        "The red contour is the closed-loop peak a second-order prototype with the required overshoot would",
        "have; the dotted one is the discrete loop's computed peak of abs(T). A type-2 loop's closed-loop zeros",
        "make the prototype's overshoot-to-peak relation approximate: the step figures above are the check.",
        "",
        f"![Nichols charts]({PLOT_FILES['nichols']})",
        "",
        "## Step and ramp responses",
        "",
        f"![Step responses and ramp errors]({PLOT_FILES['steps']})",
        "",
        "## Centring loop and the belt ripple",
        "",
        f"The micrometer's ripple (about {ripple['ripple_amplitude_mm']:g} mm, once per belt revolution of "
        f"{BELT.belt_length_m:g} m) reaches the error through S and the belt through T; the 1/n schedule makes the",
        "loop independent of speed, so only the ripple's frequency moves. abs(S) peaks at "
        f"{ripple['ripple_sensitivity_peak_db']:.3g} dB near {ripple['ripple_sensitivity_peak_speed_km_h']:.3g} km/h; "
        f"the belt follows more than 10 % of the false ripple (abs(T) > -20 dB) below "
        f"{_fmt(ripple['ripple_followed_below_km_h'], 3)} km/h. At {ripple['ripple_max_speed_km_h']:g} km/h "
        f"({ripple['ripple_frequency_at_max_speed_hz']:.3g} Hz) abs(T) is "
        f"{ripple['ripple_complementary_sensitivity_at_max_speed_db']:.3g} dB and dxi_ref carries "
        f"{ripple['ripple_dxi_ref_amplitude_at_max_speed_mm']:.3g} mm of ripple.",
        "",
    ]
    lines += _ripple_table(result)
    lines += [
        "",
        f"![Ripple sensitivity over speed]({PLOT_FILES['ripple']})",
        "",
        f"![Gain schedule]({PLOT_FILES['schedule']})",
        "",
        "## Notes",
        "",
        "- The brief's damping of about 0.69 and crossover of about 0.29 rad/s for the centring loop are the",
        "  targets of a prototype drawn from the requirements; the figures above are the real loop's.",
        "- Below the centring FB's lower bound on n the schedule stops at the bound and the loop gain falls",
        "  with n; the figures above hold above that bound.",
        "",
    ]
    return "\n".join(lines)


def summary_text(result: DesignResult) -> str:
    """A few lines for the terminal."""
    lines = []
    for lr in result.loops:
        for name, m in (("continuous", lr.continuous), ("discrete", lr.discrete)):
            lines.append(
                f"{lr.loop.key:9s} {name:10s} wc {_fmt(m.crossover_rad_s)} rad/s  PM {_fmt(m.phase_margin_deg)} deg  "
                f"GM {_fmt(m.gain_margin_db)} dB  |S|max {_fmt(m.peak_sensitivity_db)} dB  "
                f"|T|max {_fmt(m.peak_complementary_sensitivity_db)} dB  OS {_fmt(m.overshoot_pct)} %  "
                f"ts5% {_fmt(m.settling_time_5pct_s)} s"
            )
    return "\n".join(lines)


def write_report(result: DesignResult, folder: Path) -> list[Path]:
    """design.md, design.json and the PNGs into folder (created); returns the written paths."""
    folder.mkdir(parents=True, exist_ok=True)
    paths = {name: folder / file for name, file in PLOT_FILES.items()}
    _plot_nichols(result, paths["nichols"])
    _plot_bode(result.position, paths["bode_position"])
    _plot_bode(result.centering, paths["bode_centering"])
    _plot_steps(result, paths["steps"])
    _plot_ripple(result, paths["ripple"])
    _plot_schedule(result, paths["schedule"])
    md = folder / "design.md"
    md.write_text(report_markdown(result), encoding="utf-8")
    js = folder / "design.json"
    js.write_text(json_text(result), encoding="utf-8")
    return [md, js, *paths.values()]
