"""`ttb bench` and `ttb sweep`: the rig's speed, and campaigns of runs."""
from __future__ import annotations

import argparse
import sys

from tools.backends.commands import add_backend_option


def register(subparsers: argparse._SubParsersAction) -> None:
    _register_bench(subparsers)
    _register_sweep(subparsers)


def _register_bench(subparsers: argparse._SubParsersAction) -> None:
    from tools.perf.bench import DEFAULT_BASELINE_WINDOW_S, DEFAULT_CLOSED_LOOP_RUNS, DEFAULT_REPEATS, TRANSPORTS

    parser = subparsers.add_parser(
        "bench", help="real-time factors of the PLC scan, the plant, the closed loop (in-process, shm, CAN) "
                      "and a solve_ivp baseline, side by side")
    parser.add_argument("--scenario", help="scenario to measure (default: mission, else tensioning)")
    add_backend_option(parser)
    parser.add_argument("--transports", default=",".join(TRANSPORTS),
                        help=f"closed loops to run, comma-separated (default: {','.join(TRANSPORTS)})")
    parser.add_argument("--repeats", type=int, default=DEFAULT_REPEATS,
                        help=f"replays of the PLC and of the plant, the best counts (default {DEFAULT_REPEATS})")
    parser.add_argument("--closed-loop-runs", type=int, default=DEFAULT_CLOSED_LOOP_RUNS,
                        help="runs of the scenario in a row per closed loop, the best counts; the first is printed "
                             f"beside it (default {DEFAULT_CLOSED_LOOP_RUNS}; CAN runs once)")
    parser.add_argument("--baseline-window-s", type=float, default=DEFAULT_BASELINE_WINDOW_S,
                        help=f"simulated seconds the baseline runs (default {DEFAULT_BASELINE_WINDOW_S:g})")
    parser.add_argument("--json", metavar="FILE", help="write the figures as JSON (- for stdout)")
    parser.set_defaults(func=_bench)


def _bench(args: argparse.Namespace) -> int:
    from tools.errors import ConfigurationError
    from tools.perf.bench import TRANSPORTS, BenchOptions, format_table, run_bench
    from tools.run_command import write_json

    transports = tuple(t.strip() for t in args.transports.split(",") if t.strip())
    unknown = [t for t in transports if t not in TRANSPORTS]
    if unknown:
        raise ConfigurationError(f"unknown transport(s) {', '.join(unknown)}; valid: {', '.join(TRANSPORTS)}")
    if args.repeats < 1 or args.closed_loop_runs < 1:
        raise ConfigurationError("--repeats and --closed-loop-runs count runs: at least 1")
    document = run_bench(BenchOptions(scenario=args.scenario, backend=args.backend, transports=transports,
                                      repeats=args.repeats, closed_loop_runs=args.closed_loop_runs,
                                      baseline_window_s=args.baseline_window_s))
    print(format_table(document), file=sys.stderr if args.json == "-" else sys.stdout)
    if args.json:
        write_json(document, args.json)
    return 0


def _register_sweep(subparsers: argparse._SubParsersAction) -> None:
    from tools.perf.sweep import add_sweep_arguments, run_sweep_command

    parser = subparsers.add_parser(
        "sweep", help="run a scenario over a parameter grid or a seeded Monte-Carlo set, on all cores "
                      "(or a Dask cluster): table of checks per run, summary, spread plots")
    add_backend_option(parser)
    add_sweep_arguments(parser)
    parser.set_defaults(func=run_sweep_command)
