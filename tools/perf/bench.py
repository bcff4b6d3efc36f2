"""`ttb bench`: how fast the rig runs, part by part, on this machine, in one run.

One scenario (the mission; else the first of FALLBACK_SCENARIOS that
exists) is played with the test suite's integrator settings and its
full-rate trace kept, then each part is measured on the same machine in the
same process, side by side, as simulated seconds per wall second:

    rtf_plc_<backend>        the compiled PLC scan alone, per backend: the
                             scenario's input images (rebuilt from the trace's
                             in.* columns) replayed from a cold start by address
    rtf_plant                the plant alone: the trace's plant inputs (u.*)
                             replayed through its kernels by address
    rtf_closed_loop_inproc   the scenario, PLC in this process
    rtf_closed_loop_shm      the scenario, PLC in a soft-PLC process (shared memory)
    rtf_closed_loop_can      the scenario, the image over a virtual CAN bus

A closed loop is played `closed_loop_runs` times in a row (CAN once: it
runs python-can in Python every scan) and its figure is the best run, the
steady state of a process that runs scenario after scenario (a sweep
worker, the test suite); `*_first` is the process's first run, which also
pays for the first touch of its trace memory (on a virtual machine that
backs guest memory lazily, about 1 ms per MB).
    rtf_baseline             the straightforward baseline (sil/baseline.py):
                             solve_ivp per scan, controllers in plain Python,
                             over the scenario's first baseline_window_s

The replays are checked to reproduce the run exactly (`*_replay_exact`).
A closed-loop figure includes everything the scenario does (its Python
between blocks of scans, the trace, its metrics), the replays only the
part. Nothing is asserted: the goals are printed beside the figures.
Figures from a loaded machine are low: the load average is reported.
"""
from __future__ import annotations

import math
import os
import platform
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from sil.errors import ConfigurationError
from sil.baseline import BaselineSettings, PositionLoopCoefficients, run_baseline
from sil.plant import build_plant, seed_plant
from sil.plc import PlcLibrary
from sil.rig import Rig
from sil.rig.rig import observing_rigs
from sil.scenarios import SCENARIOS, Scenario, ScenarioResult, get_scenario
from sil.scenarios.bench import bench_plant_params, bench_rig
from tools.backends import available_backends, build_library
from tools.perf.replay import (images_from_trace, inputs_from_trace, output_columns, replay_plant, replay_plc,
                               replay_plc_recording)

MISSION_SCENARIO = "mission"
FALLBACK_SCENARIOS = ("tensioning", "centering-step")
TRANSPORTS = ("inproc", "shm", "can")
DEFAULT_REPEATS = 5  # replays: the least of these is the machine's own figure
DEFAULT_CLOSED_LOOP_RUNS = 3  # the scenario in a row per transport (CAN: once)
SINGLE_RUN_TRANSPORTS = ("can",)
DEFAULT_BASELINE_WINDOW_S = 3.0  # power-up, then 2.5 s of the tensioning approach
RIG_SEED = 1  # bench_rig's default seed: the plant replay starts its noise from it
# goals of the issue: (key, comparison, value, what)
GOALS = (
    ("rtf_closed_loop_inproc", ">=", 1000.0, "closed loop in-process >= 1000x real time (aim 2000x)"),
    ("rtf_closed_loop_shm", ">=", 200.0, "closed loop over shared memory >= 200x"),
    ("plc_scan_us", "<=", 0.5, "compiled PLC scan <= 0.5 us"),
    ("ratio_inproc_to_baseline", ">=", 100.0, "in-process >= 100x the baseline"),
)


@dataclass
class BenchOptions:
    scenario: str | None = None  # None: the mission, else the first fallback that exists
    backend: str | None = None  # the closed loops' backend (default: the build default)
    transports: tuple[str, ...] = TRANSPORTS
    repeats: int = DEFAULT_REPEATS
    closed_loop_runs: int = DEFAULT_CLOSED_LOOP_RUNS
    baseline_window_s: float = DEFAULT_BASELINE_WINDOW_S
    say: Callable[[str], None] = field(default=lambda text: print(text, file=sys.stderr))


def choose_scenario(name: str | None, say: Callable[[str], None]) -> Scenario:
    if name:
        return get_scenario(name)
    if MISSION_SCENARIO in SCENARIOS:
        return SCENARIOS[MISSION_SCENARIO]
    for fallback in FALLBACK_SCENARIOS:
        if fallback in SCENARIOS:
            say(f"ttb bench: no {MISSION_SCENARIO!r} scenario is registered; measuring {fallback!r} instead")
            return SCENARIOS[fallback]
    raise ConfigurationError(f"none of the scenarios {MISSION_SCENARIO}, {', '.join(FALLBACK_SCENARIOS)} exists")


def run_bench(options: BenchOptions) -> dict:
    """Every figure of one bench run, as the JSON document prints them."""
    say = options.say
    scenario = choose_scenario(options.scenario, say)
    built = build_library(options.backend)
    document: dict = {"scenario": scenario.name, "backend": built.backend, **machine()}
    _warm_up(built)

    say(f"closed loop in-process: {scenario.name} ...")
    plc = PlcLibrary(built.path, built.layout, private=True)
    rigs: list[Rig] = []
    with observing_rigs(rigs.append):  # the rigs' own full-rate traces (a scenario may return a decimated one)
        result, wall = _timed_run(scenario, plc)
    walls = [wall] + [_timed_run(scenario, plc)[1] for _ in range(max(1, options.closed_loop_runs) - 1)]
    if not rigs:
        raise ConfigurationError(f"scenario {scenario.name!r} runs no rig: nothing to measure")
    period_s = plc.tick_ns * 1e-9
    simulated = sum(rig.scan for rig in rigs) * period_s
    trace = max(rigs, key=lambda rig: rig.scan).trace  # the replays use the longest rig's run
    document.update(simulated_s=simulated, trace_columns=len(trace.names) + 1, rigs=len(rigs),
                    replayed_s=len(trace) * period_s, scenario_passed_inproc=result.passed)
    document.update(_closed_loop_figures("inproc", simulated, walls))

    images = images_from_trace(trace, built.layout)
    for backend in available_backends():
        say(f"PLC scan alone: {backend} ...")
        best, exact = _plc_alone(backend, images, trace, options.repeats)
        document[f"rtf_plc_{backend}"] = len(images) * period_s / best
        document[f"plc_scan_ns_{backend}"] = best / len(images) * 1e9
        document[f"plc_replay_exact_{backend}"] = exact
    document["plc_scan_us"] = document[f"plc_scan_ns_{built.backend}"] / 1e3

    say("plant alone ...")
    best, exact = _plant_alone(trace, period_s, options.repeats)
    document.update(rtf_plant=len(trace) * period_s / best, plant_step_ns=best / len(trace) * 1e9, plant_replay_exact=exact)

    for transport in options.transports:
        if transport == "inproc":
            continue
        say(f"closed loop over {transport} ...")
        runs = 1 if transport in SINGLE_RUN_TRANSPORTS else options.closed_loop_runs
        document.update(_closed_loop_through(transport, scenario, built, simulated, runs))

    say(f"baseline: solve_ivp per scan over {options.baseline_window_s:g} s ...")
    document.update(_baseline(options.baseline_window_s, scenario.name))
    document["ratio_inproc_to_baseline"] = document["rtf_closed_loop_inproc"] / document["rtf_baseline"]
    document["goals"] = _goals(document)
    document["load_average_end"] = os.getloadavg()[0]
    return document


def machine() -> dict:
    return {"cpu": cpu_model(), "cores": os.cpu_count(), "load_average_start": os.getloadavg()[0],
            "python": platform.python_version(), "numba": _version("numba"), "scipy": _version("scipy")}


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _version(module: str) -> str:
    return __import__(module).__version__


def _warm_up(built) -> None:
    """Load every compiled kernel (rig loop, plant, codec, replays) before anything is timed."""
    plc = PlcLibrary(built.path, built.layout, private=True)
    rig = bench_rig(plc)
    rig.run(0.01)
    trace = rig.trace
    images = images_from_trace(trace, built.layout)
    replay_plc(plc.step_address, images, plc.input_image, plc.output_image)
    _plant_alone(trace, plc.tick_ns * 1e-9, 1)


def _timed_run(scenario: Scenario, plc) -> tuple[ScenarioResult, float]:
    started = time.perf_counter()
    result = scenario.run(plc)
    return result, time.perf_counter() - started


def _plc_alone(backend: str, images: np.ndarray, trace, repeats: int) -> tuple[float, bool]:
    """Best replay time [s] of the images through this backend's scan; whether it reproduced the run."""
    built = build_library(backend)
    plc = PlcLibrary(built.path, built.layout, private=True)
    plc.init()
    replay_plc(plc.step_address, images[:100], plc.input_image, plc.output_image)  # the replay's first call
    best = math.inf
    for _ in range(max(1, repeats)):
        plc.init()
        started = time.perf_counter()
        replay_plc(plc.step_address, images, plc.input_image, plc.output_image)
        best = min(best, time.perf_counter() - started)
    plc.init()
    outputs = np.zeros((len(images), plc.output_image.size), dtype=np.uint8)
    replay_plc_recording(plc.step_address, images, plc.input_image, plc.output_image, outputs)
    columns = output_columns(outputs, built.layout)
    exact = all(np.array_equal(values, trace[name]) for name, values in columns.items())
    return best, exact


def _plant_alone(trace, period_s: float, repeats: int) -> tuple[float, bool]:
    """Best replay time [s] of the trace's plant inputs; whether the outputs reproduced the run."""
    plant = build_plant(bench_plant_params())
    u_rows = inputs_from_trace(trace, plant)
    y = np.zeros(len(plant.outputs))
    none = np.zeros((0, len(plant.outputs)))
    best = math.inf
    for _ in range(max(1, repeats)):
        x, p = plant.x0.copy(), plant.params.copy()
        seed_plant(RIG_SEED)
        started = time.perf_counter()
        replay_plant(plant.step_c.address, plant.output_c.address, x, u_rows, p, y, period_s, none)
        best = min(best, time.perf_counter() - started)
    x, p = plant.x0.copy(), plant.params.copy()
    recorded = np.zeros((len(u_rows), len(plant.outputs)))
    seed_plant(RIG_SEED)
    replay_plant(plant.step_c.address, plant.output_c.address, x, u_rows, p, y, period_s, recorded)
    exact = all(np.array_equal(recorded[:, k], trace[name]) for k, name in enumerate(plant.outputs))
    return best, exact


def _closed_loop_through(transport: str, scenario: Scenario, built, simulated_s: float, runs: int) -> dict:
    from tools.iomap.runtime import open_plc  # builds the soft-PLC runtime when needed

    options = {"interface": "virtual"} if transport == "can" else {}
    plc = open_plc(transport, built, **options)
    walls = []
    try:
        for _ in range(max(1, runs)):
            result, wall = _timed_run(scenario, plc)
            walls.append(wall)
    finally:
        plc.close()
    return {**_closed_loop_figures(transport, simulated_s, walls), f"scenario_passed_{transport}": result.passed}


def _closed_loop_figures(transport: str, simulated_s: float, walls: list[float]) -> dict:
    """The best run's real-time factor, the first run's, and every run's wall time."""
    return {f"rtf_closed_loop_{transport}": simulated_s / min(walls),
            f"rtf_closed_loop_{transport}_first": simulated_s / walls[0],
            f"wall_closed_loop_{transport}_s": min(walls), f"wall_closed_loop_{transport}_runs_s": walls}


def _baseline(window_s: float, scenario_name: str) -> dict:
    from tools.design.discretize import position_design

    design = position_design()
    coefficients = PositionLoopCoefficients(design.integrator_gain, design.poles[0], design.gains[0])
    run_baseline(bench_plant_params(), coefficients, BaselineSettings(window_s=0.01))  # the plant's Python entry points
    result = run_baseline(bench_plant_params(), coefficients, BaselineSettings(window_s=window_s))
    return {
        "rtf_baseline": result.real_time_factor,
        "baseline_window_s": result.simulated_s,
        "baseline_scenario": (f"{scenario_name}'s start: power-up, START_STOP at 0.5 s, tensioning approach at "
                              f"3 mm/s to {window_s:g} s (solve_ivp RK45 defaults over each 1 ms scan, position "
                              "loops and tensioning logic in plain Python)"),
        "baseline_rhs_per_scan": result.rhs_evaluations / len(result.t_s),
    }


def _goals(document: dict) -> list[dict]:
    goals = []
    for key, comparison, value, what in GOALS:
        if key not in document:
            continue
        measured = document[key]
        met = measured >= value if comparison == ">=" else measured <= value
        goals.append({"key": key, "goal": f"{comparison} {value:g}", "measured": measured, "met": bool(met),
                      "what": what})
    return goals


# -- output ---------------------------------------------------------------------------------------
ROWS = (
    ("closed loop, in-process", "rtf_closed_loop_inproc", None),
    ("closed loop, shared memory", "rtf_closed_loop_shm", None),
    ("closed loop, CAN (virtual bus)", "rtf_closed_loop_can", None),
    ("plant alone", "rtf_plant", "plant_step_ns"),
    ("baseline (solve_ivp per scan)", "rtf_baseline", None),
)


def format_table(document: dict) -> str:
    lines = [f"ttb bench: {document['scenario']} [{document['backend']}], {document['simulated_s']:.1f} s simulated, "
             f"full-rate trace ({document['trace_columns']} columns)",
             f"  {document['cpu']}, {document['cores']} cores, load average {document['load_average_start']:.2f}",
             f"  {'':34s} {'x real time':>12s} {'per scan':>12s}"]
    plc_rows = [(f"PLC scan alone, {key[len('rtf_plc_'):]}", key, f"plc_scan_ns_{key[len('rtf_plc_'):]}")
                for key in document if key.startswith("rtf_plc_")]
    for label, key, ns_key in [*plc_rows, *ROWS]:
        if key not in document:
            continue
        rtf = document[key]
        per_scan = document[ns_key] if ns_key else 1e6 / rtf
        runs = len(document.get(f"wall_{key[len('rtf_'):]}_runs_s", ()))
        note = f"  best of {runs}; first run {document[key + '_first']:.1f}" if runs > 1 else ""
        lines.append(f"  {label:34s} {rtf:12.1f} {_duration(per_scan):>12s}{note}")
    lines.append(f"  in-process / baseline: {document['ratio_inproc_to_baseline']:.0f}x "
                 f"(baseline over {document['baseline_window_s']:g} s of the scenario's start)")
    for goal in document["goals"]:
        mark = "met " if goal["met"] else "MISS"
        lines.append(f"  {mark} {goal['what']}: {goal['measured']:.4g}")
    return "\n".join(lines)


def _duration(ns: float) -> str:
    return f"{ns:.0f} ns" if ns < 1e4 else f"{ns / 1e3:.0f} us" if ns < 1e7 else f"{ns / 1e6:.1f} ms"
