"""`ttb run SCENARIO`: build the PLC, play a scenario against the plant,
print its metrics and checks; optionally write JSON, the trace and a plot.

The exit code is 0 when every requirement check passed, 1 otherwise.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from contextlib import nullcontext
from functools import partial
from pathlib import Path

from sil.plc import PlcLibrary
from sil.rig import Rig
from sil.rig.rig import observing_rigs
from sil.scenarios import SCENARIOS
from tools.perf.campaign import CAMPAIGN_SCENARIOS, resolve_scenario
from tools.backends import build_library
from tools.backends.commands import add_backend_option
from tools.report import write_report


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("run", help="run a SIL scenario against the compiled PLC")
    parser.add_argument("scenario", nargs="?", help="scenario name (see --list)")
    parser.add_argument("--list", action="store_true", help="list the scenarios")
    add_backend_option(parser)
    parser.add_argument("--json", metavar="FILE", help="write the result as JSON (- for stdout)")
    parser.add_argument("--trace", metavar="FILE.csv",
                        help="write the full-rate trace as CSV while the run goes (a second rig of the scenario "
                             "writes FILE-2.csv, ...)")
    parser.add_argument("--plot", metavar="FILE.png", help="plot the run")
    parser.add_argument("--report", metavar="DIR", help="write a report folder (Markdown, plots, JSON, trace)")
    parser.add_argument("--transport", choices=("inproc", "shm", "can"), default="inproc",
                        help="how the rig reaches the PLC: in this process (default), a soft-PLC process over "
                             "shared memory, or CAN (see docs/io.md)")
    parser.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    if args.list or not args.scenario:
        return _list(args)
    scenario = resolve_scenario(args.scenario)
    started = time.perf_counter()
    built = build_library(args.backend)
    plc = PlcLibrary(built.path, built.layout) if args.transport == "inproc" else _open_transport(args.transport, built)
    run_started = time.perf_counter()
    streamed: list[Rig] = []
    rigs: list[Rig] = []
    try:
        with observing_rigs(rigs.append), \
                observing_rigs(partial(_stream_trace, args.trace, streamed)) if args.trace else nullcontext():
            result = scenario.run(plc)
    finally:
        for rig in streamed:  # what ran is on disk, even when the run failed
            rig.flush_trace()
        if args.transport != "inproc":
            plc.close()
    wall_s = time.perf_counter() - run_started
    simulated_s = float(result.trace.t_s[-1] + plc.tick_ns * 1e-9) if len(result.trace) else 0.0
    document = {
        **result.as_dict(),
        "backend": built.backend,
        "transport": args.transport,
        "simulated_s": simulated_s,
        "wall_s": wall_s,
        "build_s": run_started - started,
        "real_time_factor": simulated_s / wall_s if wall_s > 0 else None,
        "seeds": [rig.seed for rig in rigs],  # of every rig the run made: a run repeats exactly with them
    }
    if args.trace and not streamed:  # a scenario without a rig (plant alone)
        result.trace.to_csv(args.trace)
    if args.plot:
        result.trace.plot(args.plot, result.plot_groups)
    if args.report:
        print(f"report: {write_report(result, document, args.report)}", file=sys.stderr)
    _emit(document, args.json)
    return 0 if result.passed else 1


def _stream_trace(path: str, streamed: list[Rig], rig: Rig) -> None:
    """Stream each rig's full-rate trace as the run goes: the first to `path`, others beside it."""
    target = Path(path)
    if streamed:
        target = target.with_name(f"{target.stem}-{len(streamed) + 1}{target.suffix}")
    rig.stream_trace(target)
    streamed.append(rig)


def _open_transport(name: str, built):
    from tools.iomap.runtime import open_plc  # builds the soft-PLC runtime when needed

    return open_plc(name, built)


def _list(args: argparse.Namespace) -> int:
    campaign = [s for name, s in CAMPAIGN_SCENARIOS.items() if name not in SCENARIOS]
    entries = [{"name": s.name, "description": s.description} for s in (*SCENARIOS.values(), *campaign)]
    if args.json:
        write_json(entries, args.json)
    else:
        for entry in entries:
            print(f"{entry['name']:28s} {entry['description']}")
    return 0


def _emit(document: dict, json_target: str | None) -> None:
    summary = sys.stderr if json_target == "-" else sys.stdout
    status = "PASSED" if document["passed"] else "FAILED"
    print(f"{document['scenario']} [{document['backend']}]: {status} "
          f"({document['simulated_s']:.2f} s simulated in {document['wall_s']:.3f} s)", file=summary)
    for check in document["checks"]:
        mark = "ok  " if check["passed"] else "FAIL"
        value = "never" if check["value"] is None else f"{check['value']:.4g}"
        print(f"  {mark} {check['name']:28s} {value:>10s}  (limit {check['comparison']} {check['limit']:g})", file=summary)
    if json_target:
        write_json(document, json_target)


def write_json(document: object, target: str) -> None:
    """The document as indented JSON into the file `target`, or on stdout for "-"."""
    text = json.dumps(document, indent=2)
    if target == "-":
        print(text)
    else:
        Path(target).write_text(text + "\n", encoding="utf-8")
