"""A warm restart keeps the RETAIN variables (of the program and of the FB
instances in it) and restarts every other variable from its initial value;
a cold restart resets both; the PLC's clock runs on through a warm restart.
The same on every transport: the library in the rig's process, a soft-PLC
process over shared memory, the PLC's node on a CAN bus; the outputs after
a restart are the in-process transport's, scan by scan."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from sil.errors import TransportError
from sil.io import layout_image, load_io_definition
from sil.plant.linear_actuator import build_linear_actuator
from sil.plc import PlcLibrary
from sil.rig import Rig
from sil.transport.base import Transport
from sil.transport.inproc import InprocTransport
from tools.backends import build_library, get_backend
from tools.backends.base import SourceFile
from tools.backends.pipeline import BuiltLibrary

IO = """layout_version = 1
task_period_ms = 1
[can]
sync_id = 0x080
[[can_frame]]
name = "BenchIncrement"
id = 0x101
sender = "bench"
cycle_ms = 10
[[can_frame]]
name = "PlcRetained"
id = 0x181
sender = "plc"
cycle_ms = 10
description = "sent on change: the frame a restart must send again"
[[can_frame]]
name = "PlcPlain"
id = 0x182
sender = "plc"
[[can_frame]]
name = "PlcInstance"
id = 0x183
sender = "plc"
[[input]]
name = "Increment"
type = "INT"
unit = ""
description = "added to every counter each scan"
can_frame = "BenchIncrement"
can_bit = 0
[[output]]
name = "RetainCount"
type = "DINT"
unit = ""
description = "RETAIN counter of the program"
can_frame = "PlcRetained"
can_bit = 0
[[output]]
name = "PlainCount"
type = "DINT"
unit = ""
description = "non-retain counter of the program"
can_frame = "PlcPlain"
can_bit = 0
[[output]]
name = "MemberKept"
type = "INT"
unit = ""
description = "RETAIN member of a non-retain FB instance"
can_frame = "PlcRetained"
can_bit = 32
[[output]]
name = "MemberLost"
type = "INT"
unit = ""
description = "non-retain member of a non-retain FB instance"
can_frame = "PlcPlain"
can_bit = 32
[[output]]
name = "InstanceLost"
type = "INT"
unit = ""
description = "non-retain member of a RETAIN FB instance"
can_frame = "PlcInstance"
can_bit = 0
"""

FB_COUNT = """FUNCTION_BLOCK FB_Count
VAR_INPUT
  Amount : INT; (* added each call *)
END_VAR
VAR_OUTPUT
  KeptOut : INT; (* Kept after the call *)
  LostOut : INT; (* Lost after the call *)
END_VAR
VAR RETAIN
  Kept : INT := 30;
END_VAR
VAR
  Lost : INT := 40;
END_VAR
Kept := Kept + Amount;
Lost := Lost + Amount;
KeptOut := Kept;
LostOut := Lost;
END_FUNCTION_BLOCK
"""

PRG_COUNT = """PROGRAM PRG_Count
VAR_EXTERNAL
  Increment : INT;
  RetainCount : DINT;
  PlainCount : DINT;
  MemberKept : INT;
  MemberLost : INT;
  InstanceLost : INT;
END_VAR
VAR RETAIN
  Retained : DINT := 100;
  RetainedCounter : FB_Count;
END_VAR
VAR
  Plain : DINT := 200;
  Counter : FB_Count;
END_VAR
Retained := Retained + INT_TO_DINT(Increment);
Plain := Plain + INT_TO_DINT(Increment);
Counter(Amount := Increment);
RetainedCounter(Amount := Increment);
RetainCount := Retained;
PlainCount := Plain;
MemberKept := Counter.KeptOut;
MemberLost := Counter.LostOut;
InstanceLost := RetainedCounter.LostOut;
END_PROGRAM
"""

SCANS_BEFORE = 7
SCANS_AFTER = 5


TRANSPORTS = ("inproc", "shm", "can")
OUTPUTS = ("RetainCount", "PlainCount", "MemberKept", "MemberLost", "InstanceLost")
PREFERRED_BACKENDS = ("matiec", "builtin")  # the transport tests need one backend: the reference where installed


def _built(backend: str, folder: Path) -> BuiltLibrary:
    io = folder / "io.toml"
    io.write_text(IO)
    return build_library(backend, io_definition=io, program="PRG_Count",
                         sources=[SourceFile("plc/FB_Count.st", FB_COUNT), SourceFile("plc/PRG_Count.st", PRG_COUNT)])


def _library(backend: str, tmp_path: Path) -> PlcLibrary:
    built = _built(backend, tmp_path)
    return PlcLibrary(built.path, built.layout, private=True)


def _outputs(rig: Rig) -> dict[str, float]:
    return {name: rig.output(name) for name in OUTPUTS}


def _counted(scans: int, since_cold: int | None = None) -> dict[str, float]:
    """The outputs after `scans` scans in all, `since_cold` of them since the last (re)initialisation."""
    fresh = scans if since_cold is None else since_cold
    return {"RetainCount": 100 + scans, "PlainCount": 200 + fresh, "MemberKept": 30 + scans,
            "MemberLost": 40 + fresh, "InstanceLost": 40 + scans}


def test_warm_restart_keeps_retain_variables_and_reinitialises_the_rest(backend: str, tmp_path: Path):
    rig = Rig(_library(backend, tmp_path), build_linear_actuator())
    rig.set_input("Increment", 1)
    rig.run_scans(SCANS_BEFORE)
    assert _outputs(rig) == _counted(SCANS_BEFORE)
    rig.restart_plc(warm=True)
    rig.run_scans(SCANS_AFTER)
    # a RETAIN FB instance keeps all its members, a plain one only its RETAIN members
    assert _outputs(rig) == _counted(SCANS_BEFORE + SCANS_AFTER, since_cold=SCANS_AFTER), \
        f"after a warm restart at scan {SCANS_BEFORE}"


def test_cold_restart_resets_retain_variables_too(backend: str, tmp_path: Path):
    rig = Rig(_library(backend, tmp_path), build_linear_actuator())
    rig.set_input("Increment", 1)
    rig.run_scans(SCANS_BEFORE)
    rig.restart_plc(warm=False)
    rig.run_scans(SCANS_AFTER)
    assert _outputs(rig) == _counted(SCANS_AFTER), f"after a cold restart at scan {SCANS_BEFORE}"


def test_the_plc_clock_runs_on_through_a_warm_restart_and_restarts_cold(backend: str, tmp_path: Path):
    plc = _library(backend, tmp_path)
    plc.init()
    for _ in range(SCANS_BEFORE):
        plc.step()
    plc.warm_restart()
    assert plc.time_ns == SCANS_BEFORE * plc.tick_ns
    plc.step()
    assert plc.time_ns == (SCANS_BEFORE + 1) * plc.tick_ns
    plc.init()
    assert plc.time_ns == 0


def test_the_first_scan_after_a_warm_restart_reads_retained_and_initial_values(backend: str, tmp_path: Path):
    plc = _library(backend, tmp_path)
    plc.init()
    plc.input_image[:] = 0
    plc.input_image[plc.layout.slot("Increment").offset] = 1
    plc.step()
    plc.warm_restart()
    plc.input_image[:] = 0  # Increment 0: each counter reads back its value right after the restart
    after = plc.step()
    retain = plc.layout.slot("RetainCount").offset
    plain = plc.layout.slot("PlainCount").offset
    assert int.from_bytes(after[retain:retain + 4].tobytes(), "little", signed=True) == 101
    assert int.from_bytes(after[plain:plain + 4].tobytes(), "little", signed=True) == 200


class _NoRestartTransport(Transport):
    name = "test-no-restart"

    def _init_internal(self) -> None:
        pass

    def _exchange_internal(self, image_in: np.ndarray, image_out: np.ndarray) -> None:
        image_out[:] = 0


def test_a_transport_without_warm_restart_says_so(tmp_path: Path):
    io = tmp_path / "io.toml"
    io.write_text(IO)
    layout = layout_image(load_io_definition(io))
    with _NoRestartTransport(layout, tick_ns=1_000_000) as transport:
        with pytest.raises(TransportError, match="not supported by the test-no-restart transport"):
            transport.warm_restart()


# -- the same on every transport ------------------------------------------------------

@pytest.fixture(scope="module")
def counting_plc(tmp_path_factory) -> BuiltLibrary:
    backend = next(name for name in PREFERRED_BACKENDS if get_backend(name).unavailable_reason() is None)
    return _built(backend, tmp_path_factory.mktemp("counting"))


@pytest.fixture
def open_counting(counting_plc):
    """open_counting(name): the counting PLC through that transport, closed after the test."""
    from tools.iomap.runtime import open_plc

    opened = []

    def make(name: str, **options) -> Transport:
        if name == "inproc":
            transport = InprocTransport(PlcLibrary(counting_plc.path, counting_plc.layout, private=True))
        else:
            if name == "can":
                options.setdefault("interface", "virtual")  # no vcan here; the SocketCAN node: tests/io
            transport = open_plc(name, counting_plc, **options)
        opened.append(transport)
        return transport

    yield make
    for transport in opened:
        transport.close()


def _plc_clock_ns(transport: Transport) -> int:
    """The PLC's own clock (not the transport's count of scans)."""
    if transport.name == "can":
        return transport.gateway.library.time_ns
    return transport.time_ns  # inproc: the library's clock; shm: what the soft-PLC publishes from it


@pytest.mark.parametrize("transport", TRANSPORTS)
def test_a_warm_restart_keeps_retain_variables_on_every_transport(open_counting, transport: str):
    plc = open_counting(transport)
    rig = Rig(plc, build_linear_actuator())
    rig.set_input("Increment", 1)
    rig.run_scans(SCANS_BEFORE)
    assert _outputs(rig) == _counted(SCANS_BEFORE)
    rig.restart_plc(warm=True)
    assert _plc_clock_ns(plc) == SCANS_BEFORE * plc.tick_ns, "the PLC's clock runs on through the restart"
    assert not plc.output_image.any(), "the outputs read 0 until the first scan after the restart"
    assert rig.input_value("Increment") == 1, "the inputs are not restarted"
    rig.run_scans(SCANS_AFTER)
    assert _outputs(rig) == _counted(SCANS_BEFORE + SCANS_AFTER, since_cold=SCANS_AFTER), \
        f"{transport}: after a warm restart at scan {SCANS_BEFORE}"
    assert _plc_clock_ns(plc) == (SCANS_BEFORE + SCANS_AFTER) * plc.tick_ns
    assert rig.scan == len(rig.trace) == SCANS_BEFORE + SCANS_AFTER, "no scan lost or added by the restart"


@pytest.mark.parametrize("transport", TRANSPORTS)
def test_a_cold_restart_resets_everything_on_every_transport(open_counting, transport: str):
    plc = open_counting(transport)
    rig = Rig(plc, build_linear_actuator())
    rig.set_input("Increment", 1)
    rig.run_scans(SCANS_BEFORE)
    rig.restart_plc(warm=False)
    assert _plc_clock_ns(plc) == 0, "a cold start restarts the PLC's clock"
    rig.run_scans(SCANS_AFTER)
    assert _outputs(rig) == _counted(SCANS_AFTER), f"{transport}: after a cold restart at scan {SCANS_BEFORE}"
    assert rig.scan == len(rig.trace) == SCANS_BEFORE + SCANS_AFTER


# (scans, Increment, then: "warm" / "cold" / None): idle stretches longer than a slow frame's
# cycle before the restarts, so a frame sent only on change is not sent again by itself
POWER_CYCLES = ((7, 1, None), (12, 0, "warm"), (3, 0, None), (5, 1, "cold"), (4, 2, "warm"), (1, 0, "warm"),
                (15, 3, None))


def _power_cycled_trace(transport: Transport):
    rig = Rig(transport, build_linear_actuator())
    for scans, increment, restart in POWER_CYCLES:
        rig.set_input("Increment", increment)
        rig.run_scans(scans)
        if restart is not None:
            rig.restart_plc(warm=restart == "warm")
    return rig.trace


@pytest.mark.parametrize("transport", ["shm", "can"])
def test_outputs_through_restarts_are_the_in_process_ones_scan_by_scan(open_counting, transport: str):
    reference = _power_cycled_trace(open_counting("inproc"))
    trace = _power_cycled_trace(open_counting(transport))
    total = sum(scans for scans, _, _ in POWER_CYCLES)
    assert len(trace) == len(reference) == total
    np.testing.assert_array_equal(trace.t_s, reference.t_s)
    for name in (*OUTPUTS, "in.Increment"):
        np.testing.assert_array_equal(trace[name], reference[name], err_msg=f"{name} over {transport}")
    # and the reference itself counts as a warm and a cold restart should
    assert reference["RetainCount"][-1] == 100 + 4 * 2 + 15 * 3 and reference["PlainCount"][-1] == 200 + 15 * 3


def test_a_free_running_soft_plc_cannot_be_restarted_between_scans(open_counting):
    plc = open_counting("shm", mode="free")
    with pytest.raises(TransportError, match="free-running soft-PLC scans on its own clock"):
        plc.warm_restart()
