"""`ttb sweep`: runs a scenario per variation on a pool of workers (or Dask),
writes the per-run table and a summary whose worst case is the run that fails."""
from __future__ import annotations

import csv
import json
import pickle

import numpy as np
import pytest

from tools.cli import main
from tools.perf.sweep import (Progress, RunRecord, RunTask, SweepPlan, check_margin, fault_word_of, run_sweep, run_task,
                              summarise, write_results)
from tools.perf.variations import BENCH_UNCERTAINTY

SCENARIO = "position-step"  # 2.4 s of virtual time: a campaign of two runs in seconds
NOMINAL_BAR, STARVED_BAR = 140.0, 25.0  # at 25 bar the valve passes too little flow to settle in 0.16 s


def _plan(engine: str = "local", workers: int = 2) -> SweepPlan:
    samples = [{"supply_pressure_bar": NOMINAL_BAR}, {"supply_pressure_bar": STARVED_BAR}]
    return SweepPlan(scenario=SCENARIO, samples=samples, seeds=[None, None], method="grid", engine=engine,
                     workers=workers)


def _check(record: RunRecord, name: str) -> dict:
    return next(c for c in record.checks if c["name"] == name)


def _assert_verdicts(records: list[RunRecord]) -> None:
    nominal, starved = records
    assert [r.index for r in records] == [0, 1]
    assert nominal.passed and not nominal.error
    assert not starved.passed
    assert not _check(starved, "settling_time_5pct_s")["passed"]
    assert _check(starved, "settling_time_5pct_s")["value"] > _check(nominal, "settling_time_5pct_s")["value"]


def test_local_pool_runs_each_variation(tmp_path):
    records, wall = run_sweep(_plan())
    _assert_verdicts(records)
    summary = summarise(_plan(), records, wall)
    assert (summary["runs"], summary["passed"], summary["failed"]) == (2, 1, 1)
    assert summary["worst_case"]["run"] == 1
    assert summary["worst_case"]["check"] == "settling_time_5pct_s"
    assert summary["worst_case"]["values"] == {"supply_pressure_bar": STARVED_BAR}
    write_results(tmp_path, _plan(), records, summary)
    rows = list(csv.DictReader((tmp_path / "runs.csv").open()))
    assert [r["passed"] for r in rows] == ["1", "0"]
    assert float(rows[1]["supply_pressure_bar"]) == STARVED_BAR
    assert json.loads((tmp_path / "summary.json").read_text())["failed"] == 1
    assert (tmp_path / "spread.png").stat().st_size > 0 and (tmp_path / "margins.png").stat().st_size > 0


def test_dask_local_cluster_gives_the_same_verdicts():
    pytest.importorskip("distributed", reason="dask.distributed is not installed (pip install distributed)")
    records, _ = run_sweep(_plan(engine="dask", workers=1))
    _assert_verdicts(records)


def test_command_writes_the_folder_and_counts_failures(tmp_path, capsys):
    out = tmp_path / "campaign"
    code = main(["sweep", SCENARIO, "--grid", f"supply_pressure_bar={NOMINAL_BAR},{STARVED_BAR}",
                 "--workers", "1", "--out", str(out), "--no-plots"])
    assert code == 1, "a failing run makes the exit code 1"
    assert "1 passed, 0 refused, 1 failed" in capsys.readouterr().out
    assert (out / "runs.csv").is_file() and (out / "summary.md").is_file()
    assert not (out / "spread.png").exists()


def test_unknown_scenario_and_bad_grid_fail_before_running(tmp_path, capsys):
    assert main(["sweep", "no-such-scenario", "--runs", "1", "--out", str(tmp_path)]) == 2
    assert "unknown scenario" in capsys.readouterr().err
    assert main(["sweep", SCENARIO, "--grid", "supply_pressure_bar=", "--out", str(tmp_path)]) == 2
    assert main(["sweep", SCENARIO, "--grid", "nonsense_axis=1", "--out", str(tmp_path)]) == 2


def test_margins_follow_the_comparison():
    assert check_margin(0.1, 0.16, "<=") == pytest.approx(0.375)
    assert check_margin(0.2, 0.16, "<=") == pytest.approx(-0.25)
    assert check_margin(150.0, 148.5, ">") == pytest.approx(1.5 / 148.5)
    assert check_margin(-0.03, 0.05, "abs<") == pytest.approx(0.4)
    assert check_margin(3.0, 0.0, "<=") == -3.0  # a zero limit: absolute
    assert check_margin(float("inf"), 20.0, "<=") == float("-inf")


def test_progress_counts_runs_and_failures(tmp_path):
    stream = (tmp_path / "progress.txt").open("w+")
    progress = Progress(4, stream)
    for passed in (True, False, True, True):
        progress.update(RunRecord(0, {}, None, passed, [], 0.1, 1.0, "here"))
    stream.seek(0)
    lines = stream.read().splitlines()
    assert lines[-1].startswith("[" + "#" * Progress.WIDTH + "] 4/4 runs, 1 failed")


# -- the summary: refusals, fault trips, worst values, failing runs ---------------------------------------
def _record(index: int, passed: bool, refused: bool = False, fault_word: int = 0, value: float = 1.0,
            error: str = "") -> RunRecord:
    checks = [] if error else [
        {"name": "overshoot_pct", "value": value, "limit": 5.0, "comparison": "<", "passed": value < 5.0,
         "margin": check_margin(value, 5.0, "<")},
        {"name": "fault_word", "value": float(fault_word), "limit": 0.0, "comparison": "<=",
         "passed": fault_word == 0, "margin": check_margin(float(fault_word), 0.0, "<=")}]
    return RunRecord(index, {"supply_pressure_bar": 120.0 + index}, 10 + index, passed, checks, 0.1, 1.0, "here",
                     error=error, refused=refused, fault_word=fault_word)


SYNTHETIC = [_record(0, True, value=1.0), _record(1, True, refused=True, value=2.0),
             _record(2, False, fault_word=0b1001000, value=3.0), _record(3, False, value=7.5),
             _record(4, False, error="RuntimeError: no library"), _record(5, False, fault_word=0b1000, value=1.5)]


def test_summary_counts_refusals_apart_and_lists_failing_runs():
    summary = summarise(SweepPlan(scenario="mission", set_name="bench-uncertainty"), SYNTHETIC, 1.0)
    assert (summary["runs"], summary["passed"], summary["refused"], summary["failed"]) == (6, 1, 1, 4)
    assert summary["set"] == "bench-uncertainty"
    assert summary["refused_runs"] == [{"run": 1, "values": {"supply_pressure_bar": 121.0}, "seed": 11}]
    failing = {r["run"]: r for r in summary["failing_runs"]}
    assert sorted(failing) == [2, 3, 4, 5]
    assert failing[2]["failed_checks"] == ["fault_word"] and failing[2]["seed"] == 12
    assert failing[3]["failed_checks"] == ["overshoot_pct"] and failing[3]["values"] == {"supply_pressure_bar": 123.0}
    assert failing[4]["error"] == "RuntimeError: no library" and failing[4]["failed_checks"] == []


def test_summary_counts_runs_per_fault_bit_and_names_them():
    summary = summarise(SweepPlan(), SYNTHETIC, 1.0)
    assert summary["trips_by_fault_bit"] == {"3": 2, "6": 1}
    assert summary["fault_bit_names"] == {"3": "PRESSURE_UP_EXT", "6": "PRESSURE_DW_INT"}


def test_summary_gives_each_checks_worst_value():
    checks = summarise(SweepPlan(), SYNTHETIC, 1.0)["checks"]
    assert checks["overshoot_pct"]["worst"] == 7.5 and checks["overshoot_pct"]["least_margin_run"] == 3
    assert (checks["overshoot_pct"]["min"], checks["overshoot_pct"]["max"]) == (1.0, 7.5)
    assert checks["fault_word"]["worst"] == float(0b1001000)


def test_summary_files_carry_the_refusals_and_trips(tmp_path):
    plan = SweepPlan(scenario="mission")
    summary = summarise(plan, SYNTHETIC, 1.0)
    write_results(tmp_path, plan, SYNTHETIC, summary, plots=False)
    document = json.loads((tmp_path / "summary.json").read_text())
    assert (document["refused"], document["failed"]) == (1, 4)
    markdown = (tmp_path / "summary.md").read_text()
    assert "1 passed, 1 refused, 4 failed" in markdown
    assert "## Fault trips" in markdown and "| 3 | PRESSURE_UP_EXT | 2 |" in markdown
    assert "## Refused runs" in markdown and "## Failing runs" in markdown
    rows = list(csv.DictReader((tmp_path / "runs.csv").open()))
    assert [(r["passed"], r["refused"], r["fault_bits"]) for r in rows[:3]] == [("1", "0", "0"), ("0", "1", "0"),
                                                                               ("0", "0", "72")]


def test_progress_does_not_count_refusals_as_failures(tmp_path):
    stream = (tmp_path / "progress.txt").open("w+")
    progress = Progress(2, stream)
    for record in SYNTHETIC[:2]:
        progress.update(record)
    stream.seek(0)
    assert "2/2 runs, 0 failed" in stream.read()


def test_fault_word_is_the_or_over_the_trace():
    assert fault_word_of({"FaultWord": np.array([0.0, 8.0, 1.0, 8.0, 0.0])}) == 9
    assert fault_word_of({"FaultWord": np.array([])}) == 0
    assert fault_word_of({}) == 0


def test_a_real_run_carries_its_fault_word_and_pickles():
    record = run_task(RunTask(SCENARIO, None, 0, {"supply_pressure_bar": NOMINAL_BAR, "drift_frame": 1.0}, 3))
    assert not record.error and record.passed and not record.refused
    assert record.fault_word == 0 and record.outcome == "passed"
    assert pickle.loads(pickle.dumps(record)) == record


def test_command_draws_a_named_set(tmp_path, capsys):
    out = tmp_path / "set"
    code = main(["sweep", SCENARIO, "--set", "bench-uncertainty", "--runs", "2", "--seed", "4", "--workers", "1",
                 "--out", str(out), "--no-plots"])
    document = json.loads((out / "summary.json").read_text())
    assert code == (0 if document["failed"] == 0 else 1)
    assert document["set"] == "bench-uncertainty" and document["runs"] == 2
    assert set(document["axes"]) == set(BENCH_UNCERTAINTY.names)
    rows = list(csv.DictReader((out / "runs.csv").open()))
    assert [r["seed"] for r in rows] == ["4", "5"] and {r["drift_frame"] for r in rows} <= {"0.0", "1.0"}
    assert main(["sweep", "--list-sets"]) == 0
    assert "bench-uncertainty" in capsys.readouterr().out
    assert main(["sweep", SCENARIO, "--set", "no-such-set", "--out", str(tmp_path)]) == 2
    assert main(["sweep", SCENARIO, "--set", "bench-uncertainty", "--grid", "air_content=0.002",
                 "--out", str(tmp_path)]) == 2
