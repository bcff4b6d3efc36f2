"""`ttb sweep`: one scenario over a parameter grid or a seeded Monte-Carlo set.

    ttb sweep                                   # tension-spin-centre, 100 runs of bench-uncertainty, all cores
    ttb sweep tension-spin-centre --set bench-uncertainty --runs 200 --seed 1
    ttb sweep tensioning --grid supply_pressure_bar=120,140,160 --grid air_content=0.002,0.008
    ttb sweep --runs 1000 --vary friction_int_n=800:2000 --engine dask --scheduler tcp://host:8786

Each run plays the scenario under one Variation (sil/scenarios/variation.py)
in a worker process with its own copy of the PLC library; a progress bar
counts the runs. Results land in the output folder:

    runs.csv       one row per run: the varied values, the noise seed, pass/fail,
                   refused, fault_bits (FaultWord ORed over the run), each requirement
                   check's value and verdict, the run's wall time
    summary.json   how many passed, were refused and failed, the worst case (the
                   run whose tightest check has the least margin, with its values),
                   per check the spread and its worst value, the runs that tripped
                   each fault bit, every refused and every failing run
    summary.md     the same for people
    spread.png     every check's values across the runs against its limit
    margins.png    each varied value against the run's least margin

Engines: `local` (the default: a process pool on this machine's cores) or
`dask` (dask.distributed: `--scheduler ADDRESS` joins a running cluster,
whose workers need this project installed; without it a LocalCluster on
loopback is started). A run is refused when its scenario reports
metrics["refused"] (the application's documented refusal to spin up a belt
it cannot centre) and all its checks hold: counted apart, neither passed nor
failed. The exit code is 0 when no run failed, 1 otherwise.
A margin is the distance of a check's value to its limit on the passing
side, relative to the limit (absolute where the limit is 0): negative fails.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import multiprocessing
import os
import sys
import threading
import time
import traceback
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Iterable, Iterator, TextIO

import numpy as np

from sil.errors import ConfigurationError
from sil.scenarios.variation import varied
from tools.perf.campaign import NAME as CAMPAIGN_SCENARIO
from tools.perf.campaign import resolve_scenario
from tools.perf.variations import AXES, SETS, axis_set, draw_set, grid, monte_carlo, \
    variation_of

DEFAULT_RUNS = 100
DEFAULT_SET = "bench-uncertainty"  # what `ttb sweep` draws from without --vary or --grid
DEFAULT_SEED = 1
ENGINES = ("local", "dask")


# -- one run ----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class RunTask:
    """What a worker needs for one run (picklable, for process pools and Dask)."""

    scenario: str
    backend: str | None
    index: int
    sample: dict[str, float]
    seed: int | None  # noise seed (None: the scenario's own)


@dataclass
class RunRecord:
    index: int
    sample: dict[str, float]
    seed: int | None
    passed: bool
    checks: list[dict]  # Check.as_dict() each, plus its margin
    wall_s: float
    simulated_s: float
    worker: str
    error: str = ""
    refused: bool = False  # the scenario refused (metrics["refused"]) with every check holding
    fault_word: int = 0  # FaultWord ORed over the whole run: every fault bit that was ever set

    @property
    def outcome(self) -> str:
        """passed, refused or failed (a refusal is not a pass)."""
        if self.refused:
            return "refused"
        return "passed" if self.passed else "failed"

    @property
    def margin(self) -> float:
        """The least margin of the run's checks (-inf for a run that failed to run)."""
        if self.error:
            return -math.inf
        return min((c["margin"] for c in self.checks), default=math.inf)


_local = threading.local()  # one PLC library per worker thread: a library's state is per loaded copy


def _library(backend: str | None):
    from sil.plc import PlcLibrary
    from tools.backends import build_library

    cached = getattr(_local, "libraries", None)
    if cached is None:
        cached = _local.libraries = {}
    if backend not in cached:
        built = build_library(backend)
        cached[backend] = PlcLibrary(built.path, built.layout, private=True)
    return cached[backend]


def run_task(task: RunTask) -> RunRecord:
    """Play one run; a failure to run is recorded, not raised (a campaign goes on)."""
    started = time.perf_counter()
    worker = f"{os.uname().nodename}:{os.getpid()}"
    try:
        plc = _library(task.backend)
        with varied(variation_of(task.sample, task.seed)):
            result = resolve_scenario(task.scenario).run(plc)
        checks = [{**c.as_dict(), "margin": check_margin(c.value, c.limit, c.comparison)} for c in result.checks]
        simulated = float(len(result.trace)) * plc.tick_ns * 1e-9
        refused = bool(result.metrics.get("refused")) and all(c["passed"] for c in checks)
        return RunRecord(task.index, task.sample, task.seed, result.passed, checks, time.perf_counter() - started,
                         simulated, worker, refused=refused, fault_word=fault_word_of(result.trace))
    except Exception as exc:  # noqa: BLE001 - the campaign records it and goes on
        detail = "".join(traceback.format_exception_only(type(exc), exc)).strip()
        return RunRecord(task.index, task.sample, task.seed, False, [], time.perf_counter() - started, 0.0, worker,
                         error=detail)


def fault_word_of(trace) -> int:
    """Every fault bit the run ever set: FaultWord ORed over the trace (0 without the column). Read
    here, not from the scenario's metrics, whose max of the word would merge bits."""
    try:
        column = np.asarray(trace["FaultWord"])
    except KeyError:
        return 0
    return int(np.bitwise_or.reduce(column.astype(np.int64))) if column.size else 0


def check_margin(value: float, limit: float, comparison: str) -> float:
    """Distance to the limit on the passing side, relative to |limit| (absolute for a zero limit)."""
    if value is None or not math.isfinite(value):
        return -math.inf
    scale = abs(limit) if limit != 0 else 1.0
    if comparison in ("<", "<="):
        return (limit - value) / scale
    if comparison in (">", ">="):
        return (value - limit) / scale
    return (limit - abs(value)) / scale  # abs<


# -- engines ----------------------------------------------------------------------------------------
def run_local(tasks: list[RunTask], workers: int) -> Iterator[RunRecord]:
    if workers <= 1:
        for task in tasks:
            yield run_task(task)
        return
    method = "fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn"
    with ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context(method)) as pool:
        for future in as_completed([pool.submit(run_task, task) for task in tasks]):
            yield future.result()


def run_dask(tasks: list[RunTask], workers: int, scheduler: str | None) -> Iterator[RunRecord]:
    try:
        from distributed import Client, LocalCluster, as_completed as dask_completed
    except ImportError:
        raise ConfigurationError("the dask engine needs dask.distributed: pip install distributed") from None
    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:  # a cluster of this machine on loopback, one single-threaded process per worker
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                               dashboard_address=None)
        client = Client(cluster)
    try:
        futures = client.map(run_task, tasks, pure=False)
        for future in dask_completed(futures):
            yield future.result()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


# -- progress -----------------------------------------------------------------------------------------
class Progress:
    """A text progress bar: redrawn in place on a terminal, a line per tenth elsewhere."""

    WIDTH = 30

    def __init__(self, total: int, stream: TextIO = sys.stderr) -> None:
        self.total, self.stream = total, stream
        self.done = self.failed = 0
        self.started = time.perf_counter()
        self.tty = stream.isatty()
        self._last_tenth = -1

    def update(self, record: RunRecord) -> None:
        self.done += 1
        self.failed += 1 if record.outcome == "failed" else 0
        tenth = self.done * 10 // max(self.total, 1)
        if self.tty or tenth != self._last_tenth or self.done == self.total:
            self._last_tenth = tenth
            end = "\n" if not self.tty or self.done == self.total else ""
            self.stream.write(("\r" if self.tty else "") + self.line() + end)
            self.stream.flush()

    def line(self) -> str:
        elapsed = time.perf_counter() - self.started
        filled = self.WIDTH * self.done // max(self.total, 1)
        eta = elapsed / self.done * (self.total - self.done) if self.done else 0.0
        return (f"[{'#' * filled}{'.' * (self.WIDTH - filled)}] {self.done}/{self.total} runs, {self.failed} failed, "
                f"{_clock(elapsed)} elapsed, ETA {_clock(eta)}")


def _clock(seconds: float) -> str:
    minutes, s = divmod(int(round(seconds)), 60)
    return f"{minutes:02d}:{s:02d}"


# -- the campaign ----------------------------------------------------------------------------------------
@dataclass
class SweepPlan:
    scenario: str = CAMPAIGN_SCENARIO
    backend: str | None = None
    samples: list[dict[str, float]] = field(default_factory=list)
    seeds: list[int | None] = field(default_factory=list)
    method: str = "monte-carlo"  # or "grid"
    set_name: str | None = None  # the named set the samples were drawn from
    engine: str = "local"
    workers: int = 0  # 0: every core
    scheduler: str | None = None

    def tasks(self) -> list[RunTask]:
        return [RunTask(self.scenario, self.backend, index, sample, seed)
                for index, (sample, seed) in enumerate(zip(self.samples, self.seeds))]


def run_sweep(plan: SweepPlan, progress: Progress | None = None) -> tuple[list[RunRecord], float]:
    """Every run of the plan (in run order) and the wall time of the campaign."""
    resolve_scenario(plan.scenario)  # an unknown name fails here, not in every worker
    from tools.backends import build_library

    build_library(plan.backend)  # built once before the workers start (they find it in the cache)
    tasks = plan.tasks()
    workers = plan.workers or os.cpu_count() or 1
    started = time.perf_counter()
    stream = run_dask(tasks, workers, plan.scheduler) if plan.engine == "dask" else run_local(tasks, workers)
    records = []
    for record in stream:
        records.append(record)
        if progress is not None:
            progress.update(record)
    return sorted(records, key=lambda r: r.index), time.perf_counter() - started


def summarise(plan: SweepPlan, records: list[RunRecord], wall_s: float) -> dict:
    by_outcome = {outcome: [r for r in records if r.outcome == outcome] for outcome in ("passed", "refused", "failed")}
    worst = min(records, key=_severity) if records else None
    return {
        "scenario": plan.scenario,
        "method": plan.method,
        "set": plan.set_name,
        "engine": plan.engine,
        "workers": plan.workers or os.cpu_count(),
        "runs": len(records),
        "passed": len(by_outcome["passed"]),
        "refused": len(by_outcome["refused"]),
        "failed": len(by_outcome["failed"]),
        "errors": sum(1 for r in records if r.error),
        "wall_s": wall_s,
        "simulated_s": sum(r.simulated_s for r in records),
        "axes": sorted({name for r in records for name in r.sample}),
        "worst_case": _worst(worst),
        "checks": _finite(_check_spread(records)),
        "trips_by_fault_bit": trips_by_fault_bit(records),
        "fault_bit_names": _fault_bit_names(records),
        "refused_runs": [{"run": r.index, "values": r.sample, "seed": r.seed} for r in by_outcome["refused"]],
        "failing_runs": [_finite(_failing(r)) for r in by_outcome["failed"]],
    }


def _check_spread(records: list[RunRecord]) -> dict[str, dict]:
    """Per check: its limit, how often it held, min and max, and its worst value (the one of least margin)."""
    checks: dict[str, dict] = {}
    for record in records:
        for c in record.checks:
            entry = checks.setdefault(c["name"], {"limit": c["limit"], "comparison": c["comparison"], "passed": 0,
                                                   "failed": 0, "min": math.inf, "max": -math.inf,
                                                   "worst": None, "least_margin": math.inf, "least_margin_run": None})
            entry["passed" if c["passed"] else "failed"] += 1
            if c["value"] is not None:
                entry["min"], entry["max"] = min(entry["min"], c["value"]), max(entry["max"], c["value"])
            if c["margin"] < entry["least_margin"] or entry["least_margin_run"] is None:
                entry["least_margin"], entry["least_margin_run"] = c["margin"], record.index
                entry["worst"] = c["value"]
    return checks


def trips_by_fault_bit(records: list[RunRecord]) -> dict[str, int]:
    """{bit: runs that set it}, bits in ascending order (keys are text: JSON's)."""
    counts: dict[int, int] = {}
    for record in records:
        for bit in range(64):
            if record.fault_word >> bit & 1:
                counts[bit] = counts.get(bit, 0) + 1
    return {str(bit): counts[bit] for bit in sorted(counts)}


def _fault_bit_names(records: list[RunRecord]) -> dict[str, str]:
    from sil.scenarios.bench import FAULT_BITS

    names = {bit: name for name, bit in FAULT_BITS.items()}
    return {bit: names.get(int(bit), "?") for bit in trips_by_fault_bit(records)}


def _failing(record: RunRecord) -> dict:
    return {"run": record.index, "values": record.sample, "seed": record.seed,
            "failed_checks": [c["name"] for c in record.checks if not c["passed"]], "error": record.error,
            "fault_word": record.fault_word}


def _severity(record: RunRecord) -> tuple[float, int]:
    """Least margin first; among equal margins (a check that never held) the run with more failures."""
    return record.margin, -sum(1 for c in record.checks if not c["passed"])


def _worst(record: RunRecord | None) -> dict | None:
    if record is None:
        return None
    binding = min(record.checks, key=lambda c: c["margin"]) if record.checks else None
    return _finite({"run": record.index, "values": record.sample, "seed": record.seed, "passed": record.passed,
                    "margin": record.margin, "error": record.error,
                    "check": binding["name"] if binding else None,
                    "value": binding["value"] if binding else None,
                    "limit": f"{binding['comparison']} {binding['limit']:g}" if binding else None})


def _finite(value):
    """JSON has no inf/NaN: they become null."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_finite(v) for v in value]
    return value


# -- output files ------------------------------------------------------------------------------------------
def write_results(folder: Path, plan: SweepPlan, records: list[RunRecord], summary: dict, plots: bool = True) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    _write_table(folder / "runs.csv", records, summary["axes"])
    (folder / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    (folder / "summary.md").write_text(summary_markdown(summary), encoding="utf-8")
    if plots and records:
        plot_spread(folder / "spread.png", records)
        if summary["axes"]:
            plot_margins(folder / "margins.png", records, summary["axes"])


def _write_table(path: Path, records: list[RunRecord], axes: list[str]) -> None:
    names = list(dict.fromkeys(c["name"] for r in records for c in r.checks))
    with path.open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["run", *axes, "seed", "passed", "refused", "fault_bits", "least_margin", *names,
                         *(f"{n}.passed" for n in names), "wall_s", "worker", "error"])
        for r in records:
            by_name = {c["name"]: c for c in r.checks}
            writer.writerow([r.index, *(r.sample.get(a, "") for a in axes), "" if r.seed is None else r.seed,
                             int(r.outcome == "passed"), int(r.refused), r.fault_word, _cell(r.margin),
                             *(_cell(by_name[n]["value"]) if n in by_name else "" for n in names),
                             *(int(by_name[n]["passed"]) if n in by_name else "" for n in names),
                             f"{r.wall_s:.3f}", r.worker, r.error])


def _cell(value) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "never" if value is None or value > 0 else "-inf"
    return f"{value:.6g}"


def summary_markdown(summary: dict) -> str:
    drawn = f"{summary['method']} of {summary['set']}" if summary.get("set") else summary["method"]
    lines = [f"# Sweep of {summary['scenario']}", "",
             f"{summary['runs']} runs ({drawn}, {summary['engine']} engine, {summary['workers']} workers): "
             f"**{summary['passed']} passed, {summary['refused']} refused, {summary['failed']} failed** "
             f"({summary['errors']} did not run); "
             f"{summary['simulated_s']:.0f} s simulated in {summary['wall_s']:.1f} s wall.", ""]
    worst = summary["worst_case"]
    if worst:
        values = ", ".join(f"{k} = {v:.4g}" for k, v in worst["values"].items()) or "the default bench"
        lines += ["## Worst case", "",
                  f"run {worst['run']} ({values}; noise seed {worst['seed']}): "
                  + (f"did not run: {worst['error']}" if worst["error"] else
                     f"{worst['check']} = {_md(worst['value'])} against {worst['limit']} "
                     f"(margin {_md(worst['margin'])})"), ""]
    lines += ["## Checks", "", "| check | limit | passed | failed | min | max | worst | least margin (run) |",
              "|---|---|---|---|---|---|---|---|"]
    for name, c in summary["checks"].items():
        lines.append(f"| {name} | {c['comparison']} {c['limit']:g} | {c['passed']} | {c['failed']} | {_md(c['min'])} | "
                     f"{_md(c['max'])} | {_md(c['worst'])} | {_md(c['least_margin'])} ({c['least_margin_run']}) |")
    lines += _trips_markdown(summary) + _runs_markdown("Refused runs", summary["refused_runs"]) \
        + _runs_markdown("Failing runs", summary["failing_runs"])
    return "\n".join(lines) + "\n"


def _trips_markdown(summary: dict) -> list[str]:
    trips = summary["trips_by_fault_bit"]
    if not trips:
        return ["", "No fault bit was set in any run."]
    names = summary.get("fault_bit_names", {})
    return ["", "## Fault trips", "", "| bit | fault | runs |", "|---|---|---|",
            *(f"| {bit} | {names.get(bit, '?')} | {count} |" for bit, count in trips.items())]


def _runs_markdown(title: str, runs: list[dict]) -> list[str]:
    if not runs:
        return []
    lines = ["", f"## {title}", "", "| run | seed | failed checks | error | values |", "|---|---|---|---|---|"]
    for r in runs:
        values = ", ".join(f"{k} = {v:.4g}" for k, v in r["values"].items())
        lines.append(f"| {r['run']} | {r['seed']} | {', '.join(r.get('failed_checks', []))} | {r.get('error', '')} | "
                     f"{values} |")
    return lines


def _md(value) -> str:
    return "never" if value is None else f"{value:.4g}"


def plot_spread(path: Path, records: list[RunRecord]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(dict.fromkeys(c["name"] for r in records for c in r.checks))
    columns = 3
    rows = max(1, math.ceil(len(names) / columns))
    fig, axes = plt.subplots(rows, columns, figsize=(11, 2.4 * rows), squeeze=False)
    for axis, name in zip(axes.flat, names):
        runs, values, colours = [], [], []
        limit = None
        for r in records:
            check = next((c for c in r.checks if c["name"] == name), None)
            if check is None or check["value"] is None:
                continue
            limit = check["limit"]
            runs.append(r.index)
            values.append(check["value"])
            colours.append("tab:green" if check["passed"] else "tab:red")
        axis.scatter(runs, values, c=colours, s=9)
        if limit is not None:
            axis.axhline(limit, color="tab:red", linewidth=1.0, linestyle="--")
            if next(c for r in records for c in r.checks if c["name"] == name)["comparison"] == "abs<":
                axis.axhline(-limit, color="tab:red", linewidth=1.0, linestyle="--")
        axis.set_title(name, fontsize=9)
        axis.tick_params(labelsize=7)
        axis.grid(True, alpha=0.3)
    for axis in list(axes.flat)[len(names):]:
        axis.set_visible(False)
    fig.supxlabel("run", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_margins(path: Path, records: list[RunRecord], axes_names: list[str]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    columns = min(4, len(axes_names))
    rows = math.ceil(len(axes_names) / columns)
    fig, axes = plt.subplots(rows, columns, figsize=(3.0 * columns, 2.5 * rows), squeeze=False, sharey=True)
    finite = [r.margin for r in records if math.isfinite(r.margin)]
    floor = min(min(finite, default=-1.0), -1.0)
    margins = [r.margin if math.isfinite(r.margin) else floor for r in records]  # never held: drawn at the floor
    colours = ["tab:green" if r.passed else "tab:red" for r in records]
    for axis, name in zip(axes.flat, axes_names):
        axis.scatter([r.sample.get(name, math.nan) for r in records], margins, c=colours, s=9)
        axis.axhline(0.0, color="tab:red", linewidth=1.0, linestyle="--")
        unit = AXES[name].unit if name in AXES else ""
        axis.set_xlabel(f"{name} [{unit}]" if unit else name, fontsize=8)
        axis.tick_params(labelsize=7)
        axis.grid(True, alpha=0.3)
    for axis in list(axes.flat)[len(axes_names):]:
        axis.set_visible(False)
    axes[0, 0].set_yscale("symlog", linthresh=0.05)  # margins near 0 and failures far below both show
    axes[0, 0].set_ylabel("least margin [-]", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


# -- the command ---------------------------------------------------------------------------------------------
def add_sweep_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scenario", nargs="?", default=CAMPAIGN_SCENARIO,
                        help=f"scenario name or file (default: {CAMPAIGN_SCENARIO})")
    parser.add_argument("--grid", action="append", default=[], metavar="AXIS=V1,V2,...",
                        help="a grid axis with its values (repeat for more axes: every combination runs)")
    parser.add_argument("--vary", action="append", default=[], metavar="AXIS[=LOW:HIGH]",
                        help="a Monte-Carlo axis, with its range or the default one (repeat; without --vary "
                             f"or --grid the set {DEFAULT_SET} is drawn)")
    parser.add_argument("--set", dest="axis_set", metavar="NAME",
                        help=f"draw the Monte-Carlo set from a named uncertainty set ({', '.join(SETS)}); "
                             "--vary adds axes or replaces ranges")
    parser.add_argument("--runs", type=int, default=DEFAULT_RUNS, help=f"Monte-Carlo runs (default {DEFAULT_RUNS})")
    parser.add_argument("--seed", type=int, default=DEFAULT_SEED,
                        help="seed of the Monte-Carlo set; run i's noise seed is seed + i (default 1)")
    parser.add_argument("--engine", choices=ENGINES, default="local",
                        help="local process pool (default) or dask.distributed")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="Dask scheduler to join (tcp://host:port); without it a local cluster is started")
    parser.add_argument("--workers", type=int, default=0, help="worker processes (default: every core)")
    parser.add_argument("--out", metavar="DIR", help="output folder (default: sweep-SCENARIO)")
    parser.add_argument("--no-plots", action="store_true", help="write the tables only")
    parser.add_argument("--list-axes", action="store_true", help="list the named axes and their ranges")
    parser.add_argument("--list-sets", action="store_true", help="list the named sets with their axes and ranges")


def plan_from_arguments(args: argparse.Namespace) -> SweepPlan:
    if args.scheduler and args.engine != "dask":
        raise ConfigurationError("--scheduler needs --engine dask")
    plan = SweepPlan(scenario=args.scenario, backend=args.backend, engine=args.engine, workers=args.workers,
                     scheduler=args.scheduler)
    if args.grid:
        if args.vary or args.axis_set:
            raise ConfigurationError("give either --grid axes or --vary axes (or a --set), not both")
        plan.method = "grid"
        plan.samples = grid(dict(_grid_axis(text) for text in args.grid))
        plan.seeds = [None] * len(plan.samples)
    else:
        ranges = dict(_vary_axis(text) for text in args.vary)
        given = {k: v for k, v in ranges.items() if v is not None}
        if args.axis_set or not ranges:  # the bench's uncertainty set unless axes are named
            chosen = axis_set(args.axis_set or DEFAULT_SET)
            plan.set_name = chosen.name
            extra = {name: given.get(name, (AXES[name].low, AXES[name].high) if name in AXES else (math.nan,) * 2)
                     for name in ranges}  # --vary with a set: an added axis, or a set axis's range replaced
            plan.samples = draw_set(chosen, args.runs, args.seed, extra)
        else:
            plan.samples = monte_carlo(list(ranges), args.runs, args.seed, given)
        plan.seeds = [args.seed + index for index in range(len(plan.samples))]
    return plan


def _grid_axis(text: str) -> tuple[str, list[float]]:
    name, _, values = text.partition("=")
    try:
        numbers = [float(v) for v in values.split(",") if v.strip()]
    except ValueError:
        raise ConfigurationError(f"--grid {text!r}: values must be numbers, AXIS=V1,V2,...") from None
    if not name or not numbers:
        raise ConfigurationError(f"--grid {text!r}: expected AXIS=V1,V2,...")
    return name.strip(), numbers


def _vary_axis(text: str) -> tuple[str, tuple[float, float] | None]:
    name, _, bounds = text.partition("=")
    if not bounds:
        return name.strip(), None
    low, _, high = bounds.partition(":")
    try:
        return name.strip(), (float(low), float(high))
    except ValueError:
        raise ConfigurationError(f"--vary {text!r}: expected AXIS=LOW:HIGH") from None


def list_axes(stream: TextIO = sys.stdout) -> None:
    for a in AXES.values():
        stream.write(f"{a.name:22s} {a.low:g}..{a.high:g} {a.unit:4s} {a.what}\n")
    stream.write("or any plant parameter by its dotted path (e.g. belt.stiffness_n_per_m=50e6:60e6)\n")


def list_sets(stream: TextIO = sys.stdout) -> None:
    for chosen in SETS.values():
        stream.write(f"{chosen.name}: {chosen.what} (docs/uncertainty.md)\n")
        for r in chosen.ranges:
            unit = AXES[r.axis].unit if r.axis in AXES else ""
            bounds = f"{r.low:.4g}..{r.high:.4g}"
            stream.write(f"  {r.axis:22s} {bounds:14s} {unit:4s} {r.source}\n")


def run_sweep_command(args: argparse.Namespace) -> int:
    if args.list_axes or args.list_sets:
        if args.list_axes:
            list_axes()
        if args.list_sets:
            list_sets()
        return 0
    plan = plan_from_arguments(args)
    folder = Path(args.out or f"sweep-{Path(plan.scenario).stem}")
    drawn = f"{plan.method} of {plan.set_name}" if plan.set_name else plan.method
    print(f"ttb sweep: {plan.scenario}, {len(plan.samples)} runs ({drawn}), {plan.engine} engine",
          file=sys.stderr)
    records, wall = run_sweep(plan, Progress(len(plan.samples)))
    summary = summarise(plan, records, wall)
    write_results(folder, plan, records, summary, plots=not args.no_plots)
    print(summary_markdown(summary))
    print(f"results: {folder}/ (runs.csv, summary.json, summary.md" + ("" if args.no_plots else ", spread.png, margins.png")
          + ")", file=sys.stderr)
    return 0 if summary["failed"] == 0 else 1


def records_as_dicts(records: Iterable[RunRecord]) -> list[dict]:
    return [_finite(asdict(r)) for r in records]
