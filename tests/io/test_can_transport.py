"""The image over CAN (python-can's virtual bus; SocketCAN vcan where present).

A lost, late, repeated or corrupt input frame is seen by the PLC as a stale
input: its comm-status bit is set in that scan (and the PLC program, which
echoes CommStatus into an output, sees it too), the frame's signals keep or
substitute their values as their on_fault says, and the next good frame
clears it. Frames captured on the bus decode with cantools and the DBC
alone.
"""
from __future__ import annotations

import cantools
import numpy as np
import pytest

from sil.errors import ConfigurationError, PeerLostError
from sil.io.canmap import crc8
from sil.plant.linear_actuator import build_linear_actuator
from sil.rig import Rig
from sil.transport.can import vcan_interfaces
from tools.iomap.dbc import BOOT_UP_NAME, CONTROL_NAME, SYNC_NAME, dbc_text

FAULT_SCAN = 60
POS_EXT_BIT = 0  # BenchPosExt is the bench's first frame: comm-status bit 0


def holding_rig(transport) -> Rig:
    rig = Rig(transport, build_linear_actuator())
    rig.set_input("HmiPosRefExt_mm", 14.0)
    rig.set_input("HmiPosRefInt_mm", 10.0)
    rig.set_input("HmiEnable", True)
    return rig


@pytest.mark.parametrize("kind", ["lose", "delay", "repeat", "corrupt"])
def test_a_bad_input_frame_is_a_stale_input_for_the_plc(open_fixture, kind):
    transport = open_fixture("can", interface="virtual")
    transport.inject("BenchPosExt", kind, at_scan=FAULT_SCAN)
    rig = holding_rig(transport)
    rig.run(0.1)
    status = np.array(transport.comm_status_log)
    assert status[FAULT_SCAN] == 1 << POS_EXT_BIT, f"scan {FAULT_SCAN}: {kind} frame not seen as stale"
    others = np.delete(np.arange(len(status)), FAULT_SCAN)
    assert np.all(status[others] == 0), f"stale at scans {np.nonzero(status)[0]}, only {FAULT_SCAN} expected"
    trace = rig.trace
    assert trace["CommStatusSeen"][FAULT_SCAN] == 1 << POS_EXT_BIT, "the PLC program must read it in that scan"
    # HmiEnable travels on that frame with on_fault = "value" 0: the loop is off for the stale scan
    assert trace["ValveCmdExtRaw"][FAULT_SCAN] == 0 and trace["ValveCmdExtRaw"][FAULT_SCAN - 1] != 0
    assert trace["ValveCmdExtRaw"][FAULT_SCAN + 1] != 0


def test_a_slow_frame_is_stale_only_when_its_cycle_passes_without_it(open_fixture):
    transport = open_fixture("can", interface="virtual")
    transport.inject("BenchRefExt", "lose", at_scan=20, count=10)  # every transmission of one 10 ms cycle
    rig = holding_rig(transport)
    rig.run(0.05)
    status = np.array(transport.comm_status_log)
    ref_bit = 1 << 2  # BenchRefExt is the bench's third frame
    stale = np.nonzero(status & ref_bit)[0]
    assert list(stale) == list(range(20, 30)), f"stale scans {list(stale)}"
    assert trace_value(rig, "HeartbeatSeen", 40) == 41, "the other frames were fresh all along"


def trace_value(rig: Rig, name: str, scan: int) -> float:
    return float(rig.trace[name][scan])


def test_lost_output_frames_hold_the_outputs_until_the_watchdog_drops_them(open_fixture):
    transport = open_fixture("can", interface="virtual", watchdog_ms=20)
    transport.inject("PlcValves", "lose", at_scan=30, count=40)
    rig = holding_rig(transport)
    rig.run(0.1)
    command = rig.trace["u.valve_ext_pct"]  # what reached the plant, one scan after the PLC wrote it
    held = command[31]
    assert held != 0.0
    assert np.all(command[31:31 + 19] == held), "a lost frame leaves the outputs as they were"
    assert np.all(command[31 + 20:71] == 0.0), "after the 20 ms watchdog the valve output is 0 V"
    assert command[72] != 0.0, "the next good frame brings the command back"


def test_captured_frames_decode_with_cantools_and_the_dbc_alone(open_fixture, fixture_layout):
    database = cantools.database.load_string(dbc_text(fixture_layout), "dbc")
    transport = open_fixture("can", interface="virtual", capture=True)
    rig = holding_rig(transport)
    rig.run(0.015)
    rig.restart_plc(warm=True)
    rig.run(0.015)
    frames = transport.captured()
    counters: dict[str, list[int]] = {}
    syncs = []
    restart_frames = []
    position_mm = []
    for frame in frames:
        message = database.get_message_by_frame_id(frame.arbitration_id)
        decoded = message.decode(bytes(frame.data), decode_choices=False)
        if message.name in (CONTROL_NAME, BOOT_UP_NAME):
            restart_frames.append((len(syncs), message.name, decoded))
            continue
        if message.name == SYNC_NAME:
            syncs.append(decoded["SyncCycle"])
            continue
        counters.setdefault(message.name, []).append(decoded[f"{message.name}_Counter"])
        crc_input = bytes((frame.arbitration_id & 0xFF, frame.arbitration_id >> 8)) + bytes(frame.data[:-1])
        assert decoded[f"{message.name}_CRC"] == crc8(crc_input)
        if message.name == "BenchPosExt":
            position_mm.append(decoded["PosExtRaw"])
    assert syncs == list(range(30))
    assert restart_frames == [(15, CONTROL_NAME, {"ControlCommand": 0x81, "ControlNode": 1}),
                              (15, BOOT_UP_NAME, {"BootUpState": 0})], "the restart between cycles 14 and 15"
    for name, values in counters.items():
        assert all((b - a) % 16 == 1 for a, b in zip(values, values[1:])), f"{name} counter {values}"
    assert len(counters["BenchPosExt"]) == 30 and len(counters["BenchRefExt"]) == 3, "1 ms frames and 10 ms frames"
    # what the bus carried is what the plant's transducer read, in mm
    assert position_mm == pytest.approx(list(np.round(rig.trace["pos_ext_mm"] * 100) / 100), abs=1e-9)


def test_a_plc_node_that_does_not_answer_the_restart_is_reported(open_fixture):
    transport = open_fixture("can", interface="virtual", timeout_s=0.2)
    rig = holding_rig(transport)
    rig.run(0.01)
    transport.gateway._control = lambda data: None  # a node that ignores the control frame: no boot-up
    with pytest.raises(PeerLostError, match="sent no boot-up within 0.2 s after the warm-restart request"):
        rig.restart_plc(warm=True)


def test_an_unknown_frame_or_fault_is_refused(open_fixture):
    transport = open_fixture("can", interface="virtual")
    with pytest.raises(ConfigurationError, match="no CAN frame 'Nope'; frames: BenchPosExt"):
        transport.inject("Nope", "lose", at_scan=1)
    with pytest.raises(ConfigurationError, match="unknown bus fault 'drop'; valid: lose, delay, repeat, corrupt"):
        transport.inject("BenchPosExt", "drop", at_scan=1)


def test_on_vcan_the_soft_plc_is_the_plc_s_can_node(open_fixture):
    """Where the host has vcan, the soft-PLC process is the PLC's CAN node; where it has
    none, asking for SocketCAN says so and `auto` takes the virtual bus."""
    if not vcan_interfaces():
        with pytest.raises(ConfigurationError, match="no SocketCAN vcan interface on this host"):
            open_fixture("can", interface="socketcan")
        transport = open_fixture("can", interface="auto")
        assert transport.process is None and transport.gateway is not None, "auto falls back to the virtual bus"
        return
    transport = open_fixture("can", interface="socketcan")
    assert transport.process is not None and transport.gateway is None
    rig = holding_rig(transport)
    rig.run(0.1)
    assert rig.trace["HeartbeatSeen"][-1] == 100 and rig.trace["PlcHeartbeat"][-1] == 100
    reference = holding_rig(open_fixture("can", interface="virtual"))
    reference.run(0.1)
    for each in (rig, reference):  # a warm restart of the soft-PLC node: as on the virtual bus, scan by scan
        each.restart_plc(warm=True)
        each.run(0.05)
    for name in ("PlcHeartbeat", "HeartbeatSeen", "ValveCmdExtRaw", "CommStatusSeen"):
        np.testing.assert_array_equal(rig.trace[name], reference.trace[name], err_msg=name)
