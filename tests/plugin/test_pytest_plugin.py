"""The pytest plugin as a user meets it: a few-line SIL test, and the trace
paths printed when such a test fails."""
from __future__ import annotations

import pytest

pytest_plugins = ["pytester"]

MANUAL_MODE = {"EStopOk": True, "HmiEnable": True, "HmiManualMode": True}

USER_TEST = '''
def test_hold(ttb_rig):
    rig = ttb_rig()
    for name, value in {"EStopOk": True, "HmiEnable": True, "HmiManualMode": True,
                        "HmiPosRefExt_mm": 10.0, "HmiPosRefInt_mm": 10.0}.items():
        rig.set_input(name, value)
    rig.run(5.0)
    assert abs(rig.plant_value("pos_ext_mm") - 10.0) < 0.05

def test_fails_on_purpose(ttb_rig):
    rig = ttb_rig()
    rig.run(0.1)
    assert rig.plant_value("pos_ext_mm") > 50.0, "the pistons start retracted"
'''


def test_fixture_gives_a_ready_rig(ttb_rig):
    rig = ttb_rig()
    for name, value in MANUAL_MODE.items():
        rig.set_input(name, value)
    rig.set_input("HmiPosRefExt_mm", 12.0)
    rig.set_input("HmiPosRefInt_mm", 10.0)
    rig.run(6.0)
    assert rig.plant_value("pos_ext_mm") == pytest.approx(12.0, abs=0.05)
    assert rig.plant_value("pos_int_mm") == pytest.approx(10.0, abs=0.05)


def test_readme_example_runs(ttb_rig):
    from pathlib import Path

    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    example = readme.split("```python\n", 1)[1].split("```", 1)[0]
    namespace: dict = {}
    exec(compile(example, "README.md", "exec"), namespace)
    tests = [f for name, f in namespace.items() if name.startswith("test_")]
    assert tests, "the README's example defines a test"
    for test in tests:
        test(ttb_rig)


def test_failing_user_test_reports_trace_and_plot(pytester, backend):
    pytester.makepyfile(test_user=USER_TEST)
    result = pytester.runpytest_subprocess("--ttb-backend", backend, "--junitxml=report.xml")
    result.assert_outcomes(passed=1, failed=1)
    result.stdout.fnmatch_lines(["*ttb rig trace*", "trace: *rig0-trace.csv", "plot:  *rig0-trace.png"])
    assert (pytester.path / "report.xml").read_text().count("<testcase") == 2


def test_transport_option_puts_a_soft_plc_between(pytester):
    pytester.makepyfile(test_user=USER_TEST.split("def test_fails_on_purpose")[0] + """
def test_through_shared_memory(ttb_rig):
    rig = ttb_rig()
    rig.run(0.01)
    assert rig.transport.name == "shm"
    rig.restart_plc(warm=True)  # a power cycle of the soft-PLC, RETAIN kept
    rig.run(0.01)
    assert rig.scan == 20 and rig.transport.time_ns == 20 * rig.transport.tick_ns
""")
    result = pytester.runpytest_subprocess("--ttb-transport", "shm")
    result.assert_outcomes(passed=2)
