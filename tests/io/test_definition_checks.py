"""The I/O definition refuses what could not be wired, naming the line; the
project's own list is complete and consistent."""
from __future__ import annotations

from pathlib import Path

import pytest

from sil.errors import ConfigurationError
from sil.io import layout_image, load_io_definition
from sil.io.canmap import build_can_map
from tools.iomap import DEFINITION

HEAD = "layout_version = 1\ntask_period_ms = 1\n"
CAN = '[[can_frame]]\nname = "F1"\nid = 0x101\nsender = "bench"\n'


def signal(name: str, kind: str = "input", **fields: object) -> str:
    lines = [f"[[{kind}]]", f'name = "{name}"']
    fields = {"type": "INT", "unit": "", "description": "x", **fields}
    for key, value in fields.items():
        text = f'"{value}"' if isinstance(value, str) else ("true" if value is True else
                                                              str(list(value)) if isinstance(value, tuple) else value)
        lines.append(f"{key} = {text}")
    return "\n".join(lines) + "\n"


def load(tmp_path: Path, *parts: str):
    path = tmp_path / "io.toml"
    path.write_text(HEAD + "".join(parts))
    return load_io_definition(path)


def line_of(tmp_path: Path, text: str, occurrence: int = 1) -> int:
    lines = (tmp_path / "io.toml").read_text().splitlines()
    hits = [n for n, line in enumerate(lines, start=1) if line.startswith(text)]
    return hits[occurrence - 1]


def refused(tmp_path: Path, *parts: str) -> str:
    with pytest.raises(ConfigurationError) as caught:
        load(tmp_path, *parts)
    return str(caught.value)


def test_a_type_that_does_not_fit_its_terminal_is_refused_at_its_line(tmp_path):
    message = refused(tmp_path, signal("Pressure", type="DINT", terminal="EL3152", slot=1, channel=1))
    assert f"io.toml:{line_of(tmp_path, 'type =')}:" in message
    assert "DINT of Pressure does not fit the raw format of EL3152" in message and "use INT" in message


def test_a_range_beyond_the_raw_format_is_refused(tmp_path):
    message = refused(tmp_path, signal("Pressure", terminal="EL3152", slot=1, channel=1, unit="bar",
                                       eng_per_raw=250.0 / 32767, range=(0.0, 400.0)))
    assert f"io.toml:{line_of(tmp_path, 'range =')}:" in message
    assert "needs raw 0..52427" in message and "EL3152's 0..32767" in message


def test_an_unknown_unit_is_refused_at_its_line(tmp_path):
    message = refused(tmp_path, signal("A"), signal("B", unit="mmm"))
    assert f"io.toml:{line_of(tmp_path, 'unit =', 2)}: unknown unit 'mmm' of B" in message


@pytest.mark.parametrize("unit", ["mm", "0.01 mm", "bar (EL3152 counts: 20 mA = 250 bar)", "EL4132 counts", "%", ""])
def test_the_units_of_the_definition_are_known(tmp_path, unit):
    assert load(tmp_path, signal("A", unit=unit)).signals[0].unit == unit


def test_two_signals_on_one_terminal_channel_are_an_address_overlap(tmp_path):
    message = refused(tmp_path, signal("A", terminal="EL3102", slot=4, channel=2),
                      signal("B", terminal="EL3102", slot=4, channel=2))
    assert f"io.toml:{line_of(tmp_path, 'channel =', 2)}: address overlap: slot 4 channel 2" in message
    assert "already wired to A" in message


def test_explicit_addresses_that_overlap_are_refused(tmp_path):
    message = refused(tmp_path, signal("A", type="DINT", address="%ID4"), signal("B", address="%IW6"))
    assert f"io.toml:{line_of(tmp_path, 'address =', 2)}: address overlap: B at %IW6 shares bytes with A" in message


def test_an_address_that_does_not_fit_its_type_is_refused(tmp_path):
    message = refused(tmp_path, signal("A", type="DINT", address="%IW4"))
    assert "type DINT of A does not fit %IW4 (a 16-bit location); use %ID" in message


def test_explicit_addresses_are_laid_out_and_others_flow_around_them(tmp_path):
    definition = load(tmp_path, signal("A"), signal("B", type="DINT", address="%ID4"), signal("C"), signal("D"))
    layout = layout_image(definition)
    offsets = {s.signal.name: s.offset for s in layout.inputs}
    assert offsets == {"A": 0, "B": 4, "C": 2, "D": 8}


def test_can_bits_that_overlap_are_refused(tmp_path):
    message = refused(tmp_path, CAN, signal("A", can_frame="F1", can_bit=0), signal("B", can_frame="F1", can_bit=8))
    assert f"io.toml:{line_of(tmp_path, 'can_bit =', 2)}: CAN bit overlap in F1: B bits 8..23 and A" in message


def test_a_signal_beyond_the_payload_of_its_frame_is_refused(tmp_path):
    message = refused(tmp_path, CAN, signal("A", type="DINT", can_frame="F1", can_bit=32))
    assert "does not fit the 52 signal bits of F1" in message


def test_an_input_on_a_frame_the_plc_sends_is_refused(tmp_path):
    frame = CAN.replace('sender = "bench"', 'sender = "plc"')
    message = refused(tmp_path, frame, signal("A", can_frame="F1", can_bit=0))
    assert "A is an input of the PLC but frame F1 is sent by the plc" in message


def test_a_frame_on_the_plc_node_s_boot_up_id_is_refused(tmp_path):
    message = refused(tmp_path, CAN.replace("id = 0x101", "id = 0x701"))
    assert "frame F1 uses id 0x701, the PLC node's boot-up id" in message


def test_a_can_fd_frame_needs_fd(tmp_path):
    message = refused(tmp_path, CAN + "length = 64\n")
    assert "frame F1 of 64 bytes is a CAN FD frame: set fd = true in [can]" in message


def test_the_comm_status_must_be_an_unsigned_input_off_the_bus(tmp_path):
    message = refused(tmp_path, CAN, signal("Status", role="comm-status", can_frame="F1", can_bit=0, type="WORD"))
    assert "the comm-status is produced on the PLC side" in message
    assert "unsigned integer type" in refused(tmp_path, signal("Beat", role="heartbeat"))


def test_the_project_definition_loads_and_travels_whole_on_can():
    definition = load_io_definition(DEFINITION)
    assert definition.off_can() == (), "every signal of plc/io.toml needs can_frame and can_bit"
    can_map = build_can_map(layout_image(definition))
    assert can_map.comm_status is not None and can_map.comm_status.signal.name == "CommStatus"
    assert definition.with_role("heartbeat", "input") is not None and definition.with_role("heartbeat", "output")
    for frame in can_map.frames:
        assert frame.length <= 64 and all(s.start_bit + s.bits <= frame.frame.payload_bits for s in frame.signals)


def test_the_project_wires_each_rack_terminal_fully():
    for item in load_io_definition(DEFINITION).signals:
        kind = item.terminal_kind
        if kind is not None and kind.on_rack:
            assert item.slot is not None and 1 <= item.channel <= kind.channels, item.name
