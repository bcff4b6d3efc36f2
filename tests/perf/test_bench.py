"""`ttb bench` measures what it says: every figure present, the replays it times
reproduce the run, the fallback scenario is named. No figure is judged here."""
from __future__ import annotations

import json
import math

import pytest

from sil.scenarios import SCENARIOS
from tools.backends import available_backends
from tools.cli import main
from tools.perf.bench import (FALLBACK_SCENARIOS, MISSION_SCENARIO, BenchOptions, choose_scenario, format_table,
                              run_bench)

SCENARIO = "position-step"  # 2.4 s of virtual time


@pytest.fixture(scope="module")
def document() -> dict:
    messages: list[str] = []
    options = BenchOptions(scenario=SCENARIO, transports=("inproc", "shm"), repeats=1, closed_loop_runs=2,
                           baseline_window_s=0.05, say=messages.append)
    result = run_bench(options)
    result["messages"] = messages
    return result


def test_every_figure_is_there_and_positive(document):
    keys = ["rtf_plant", "rtf_closed_loop_inproc", "rtf_closed_loop_shm", "rtf_baseline",
            *(f"rtf_plc_{b}" for b in available_backends())]
    for key in keys:
        assert math.isfinite(document[key]) and document[key] > 0.0, key
    assert document["scenario"] == SCENARIO
    assert document["cpu"] and document["cores"] >= 1
    assert document["simulated_s"] == pytest.approx(2.4, abs=0.01)
    assert document["rigs"] == 1 and document["replayed_s"] == pytest.approx(document["simulated_s"])
    assert document["baseline_window_s"] == pytest.approx(0.05)
    assert "solve_ivp" in document["baseline_scenario"]
    assert {g["key"] for g in document["goals"]} >= {"rtf_closed_loop_inproc", "plc_scan_us"}


def test_closed_loops_report_the_best_and_the_first_run(document):
    for transport in ("inproc", "shm"):
        walls = document[f"wall_closed_loop_{transport}_runs_s"]
        assert len(walls) == 2 and all(w > 0.0 for w in walls), transport
        assert document[f"rtf_closed_loop_{transport}"] == pytest.approx(document["simulated_s"] / min(walls))
        assert document[f"rtf_closed_loop_{transport}_first"] == pytest.approx(document["simulated_s"] / walls[0])
    assert "best of 2; first run" in format_table(document)


def test_replays_reproduce_the_run(document):
    assert document["plant_replay_exact"]
    for backend in available_backends():
        assert document[f"plc_replay_exact_{backend}"], backend


def test_the_scenario_ran_the_same_through_each_transport(document):
    assert document["scenario_passed_inproc"] and document["scenario_passed_shm"]


def test_fallback_is_said():
    said: list[str] = []
    scenario = choose_scenario(None, said.append)
    if MISSION_SCENARIO in SCENARIOS:
        assert scenario.name == MISSION_SCENARIO and not said
    else:
        assert scenario.name == next(n for n in FALLBACK_SCENARIOS if n in SCENARIOS)
        assert MISSION_SCENARIO in said[0] and scenario.name in said[0]


def test_command_writes_json(tmp_path, capsys):
    target = tmp_path / "bench.json"
    assert main(["bench", "--scenario", SCENARIO, "--transports", "inproc", "--repeats", "1",
                 "--baseline-window-s", "0.02", "--json", str(target)]) == 0
    written = json.loads(target.read_text())
    assert written["rtf_closed_loop_inproc"] > 0 and "rtf_closed_loop_shm" not in written
    assert "x real time" in capsys.readouterr().out
    assert main(["bench", "--transports", "carrier-pigeon"]) == 2
