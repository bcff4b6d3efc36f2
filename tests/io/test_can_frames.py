"""Frames as the DBC describes them: our encoder, the soft-PLC's C codec and
cantools (with the DBC alone) read the same bits; the CRC is the one the
DBC's comment names, recomputed here from its definition; the receiver's
checks catch a repeated, old or corrupt frame alike in Python and in C."""
from __future__ import annotations

import ctypes

import cantools
import numpy as np
import pytest

from sil.io.canmap import (ACCEPTED, BOOT_UP_ID, CONTROL_ID, CONTROL_WARM_RESTART, CORRUPT, OLD, REPEATED,
                           FrameMonitor, FrameSender, build_can_map, control_command, control_data)
from tools.iomap import project_layout
from tools.iomap.dbc import dbc_text

C_VERDICTS = {0: ACCEPTED, 1: CORRUPT, 2: REPEATED, 3: OLD}


def reference_crc8_j1850(data: bytes) -> int:
    """CRC-8 SAE J1850 bit by bit: polynomial 0x1D, initial 0xFF, final XOR 0xFF."""
    crc = 0xFF
    for byte in data:
        for bit in range(7, -1, -1):
            top = ((crc >> 7) ^ (byte >> bit)) & 1
            crc = ((crc << 1) & 0xFF) ^ (0x1D if top else 0)
    return crc ^ 0xFF


def random_image(rng: np.random.Generator, layout, direction: str) -> np.ndarray:
    size = layout.input_area_bytes if direction == "input" else layout.output_area_bytes
    image = rng.integers(0, 256, size, dtype=np.uint8)
    for slot in layout.inputs if direction == "input" else layout.outputs:
        if slot.signal.iec_type == "BOOL":
            image[slot.offset] = rng.integers(0, 2)
        elif slot.signal.iec_type == "REAL":  # a finite value: NaN never compares equal
            image[slot.offset:slot.offset + 4] = np.frombuffer(np.float32(rng.normal(0, 100)).tobytes(), np.uint8)
    return image


def eng_value(layout, slot, image: np.ndarray) -> float:
    signal = slot.signal
    raw_bytes = image[slot.offset:slot.offset + signal.size_bytes].tobytes()
    if signal.iec_type == "REAL":
        raw = float(np.frombuffer(raw_bytes, np.float32)[0])
    elif signal.iec_type == "BOOL":
        raw = float(raw_bytes[0] != 0)
    else:
        raw = float(int.from_bytes(raw_bytes, "little", signed=signal.iec_type in ("SINT", "INT", "DINT", "LINT")))
    return signal.to_eng(raw)


@pytest.fixture(scope="module", params=["project", "fixture"])
def layout(request, fixture_layout):
    return project_layout() if request.param == "project" else fixture_layout


def test_cantools_decodes_our_frames_to_the_image_s_engineering_values(layout):
    database = cantools.database.load_string(dbc_text(layout), "dbc")
    rng = np.random.default_rng(7)
    for frame in build_can_map(layout).frames:
        image = random_image(rng, layout, frame.frame.direction)
        data = frame.pack(image, counter=5)
        decoded = database.decode_message(frame.frame_id, data, decode_choices=False)
        for item in frame.signals:
            expected = eng_value(layout, item.slot, image)
            assert decoded[item.slot.signal.name] == pytest.approx(expected, rel=1e-6, abs=1e-9), item.slot.signal.name
        assert decoded[f"{frame.frame.name}_Counter"] == 5
        crc_input = bytes((frame.frame_id & 0xFF, frame.frame_id >> 8)) + data[:-1]
        assert decoded[f"{frame.frame.name}_CRC"] == reference_crc8_j1850(crc_input) == data[-1]


def test_unpack_restores_exactly_the_bytes_that_travel(layout):
    rng = np.random.default_rng(11)
    for frame in build_can_map(layout).frames:
        image = random_image(rng, layout, frame.frame.direction)
        copy = np.zeros_like(image)
        frame.unpack(frame.pack(image, 0), copy)
        for item in frame.signals:
            window = slice(item.slot.offset, item.slot.offset + item.slot.signal.size_bytes)
            assert np.array_equal(copy[window], image[window] if not item.is_bool else (image[window] != 0))


@pytest.fixture(scope="module")
def c_codec(softplc):
    """The soft-PLC's C frame codec, built for the fixture layout."""
    library = ctypes.CDLL(str(softplc.client_library))
    p, i32 = ctypes.c_void_p, ctypes.c_int32
    for name, restype, argtypes in (("ttb_can_probe_frame_count", i32, []), ("ttb_can_probe_frame_id", i32, [i32]),
                                    ("ttb_can_probe_frame_length", i32, [i32]),
                                    ("ttb_can_probe_pack", None, [i32, p, i32, p]),
                                    ("ttb_can_probe_unpack", None, [i32, p, p]),
                                    ("ttb_can_probe_monitor_reset", None, []),
                                    ("ttb_can_probe_receive", i32, [i32, p, i32]),
                                    ("ttb_can_probe_end_cycle", i32, [i32]),
                                    ("ttb_can_probe_control_command", i32, [p, i32]),
                                    ("ttb_can_probe_ids", i32, [i32]),
                                    ("ttb_can_probe_due_after_restart", i32, [i32, p, i32]),
                                    ("ttb_can_probe_counter_after_restart", i32, [i32, p])):
        function = getattr(library, name)
        function.restype, function.argtypes = restype, argtypes
    return library


def test_the_c_codec_packs_and_unpacks_as_python_does(c_codec, fixture_layout):
    frames = build_can_map(fixture_layout).frames
    by_id = {f.frame_id: f for f in frames}
    assert c_codec.ttb_can_probe_frame_count() == len(frames)
    rng = np.random.default_rng(3)
    for index in range(len(frames)):
        frame = by_id[c_codec.ttb_can_probe_frame_id(index)]
        assert c_codec.ttb_can_probe_frame_length(index) == frame.length
        for counter in (0, 9, 15):
            image = random_image(rng, fixture_layout, frame.frame.direction)
            data = (ctypes.c_uint8 * frame.length)()
            c_codec.ttb_can_probe_pack(index, image.ctypes.data, counter, data)
            assert bytes(data) == frame.pack(image, counter), frame.frame.name
            back = np.zeros_like(image)
            c_codec.ttb_can_probe_unpack(index, data, back.ctypes.data)
            python_back = np.zeros_like(image)
            frame.unpack(bytes(data), python_back)
            assert np.array_equal(back, python_back)


def test_the_receivers_refuse_repeated_old_and_corrupt_frames_alike(c_codec, fixture_layout):
    frame = build_can_map(fixture_layout).frames[0]
    image = np.zeros(fixture_layout.input_area_bytes, dtype=np.uint8)
    corrupt = bytearray(frame.pack(image, 3))
    corrupt[1] ^= 0x10
    sequence = [frame.pack(image, 1), frame.pack(image, 2), frame.pack(image, 2), frame.pack(image, 1),
                bytes(corrupt), frame.pack(image, 4), frame.pack(image, 13), frame.pack(image, 5)]
    expected = [ACCEPTED, ACCEPTED, REPEATED, OLD, CORRUPT, ACCEPTED, OLD, ACCEPTED]
    monitor = FrameMonitor(frame)
    assert [monitor.receive(d) for d in sequence] == expected
    c_codec.ttb_can_probe_monitor_reset()
    index = next(i for i in range(c_codec.ttb_can_probe_frame_count())
                 if c_codec.ttb_can_probe_frame_id(i) == frame.frame_id)
    c_verdicts = [C_VERDICTS[c_codec.ttb_can_probe_receive(index, d, len(d))] for d in sequence]
    assert c_verdicts == expected


def test_after_an_outage_longer_than_the_counter_window_the_receiver_resynchronises(c_codec, fixture_layout):
    frame = build_can_map(fixture_layout).frames[0]
    image = np.zeros(fixture_layout.input_area_bytes, dtype=np.uint8)
    first, again = frame.pack(image, 1), frame.pack(image, 10)  # a jump of 9: old, unless the gap was long
    index = next(i for i in range(c_codec.ttb_can_probe_frame_count())
                 if c_codec.ttb_can_probe_frame_id(i) == frame.frame_id)
    for gap, expected in ((2, OLD), (8, ACCEPTED)):
        monitor = FrameMonitor(frame)
        c_codec.ttb_can_probe_monitor_reset()
        assert monitor.receive(first) == ACCEPTED
        assert C_VERDICTS[c_codec.ttb_can_probe_receive(index, first, len(first))] == ACCEPTED
        stale = [monitor.end_cycle() for _ in range(gap)]
        c_stale = [bool(c_codec.ttb_can_probe_end_cycle(index)) for _ in range(gap)]
        assert stale == c_stale == [False] + [True] * (gap - 1)
        assert monitor.receive(again) == expected
        assert C_VERDICTS[c_codec.ttb_can_probe_receive(index, again, len(again))] == expected


def test_the_c_node_reads_the_restart_control_frame_as_the_bench_writes_it(c_codec):
    """The soft-PLC's CAN node (SocketCAN, not run here without vcan) and the rig agree on the
    warm restart's control frame: ids, command, node addressing."""
    assert [c_codec.ttb_can_probe_ids(i) for i in range(3)] == [CONTROL_ID, BOOT_UP_ID, CONTROL_WARM_RESTART]
    for data in (control_data(CONTROL_WARM_RESTART), control_data(CONTROL_WARM_RESTART, node=0),
                 control_data(CONTROL_WARM_RESTART, node=2), bytes((CONTROL_WARM_RESTART,)), control_data(0x01)):
        assert c_codec.ttb_can_probe_control_command(data, len(data)) == (control_command(data) or 0), data.hex()
    assert control_command(control_data(CONTROL_WARM_RESTART, node=2)) is None, "another node's command"


def test_after_a_restart_the_node_sends_a_frame_on_change_again_with_its_counter_running_on(c_codec, fixture_layout):
    frame = next(f for f in build_can_map(fixture_layout).frames if f.cycle_scans > 1)  # sent on change
    index = next(i for i in range(c_codec.ttb_can_probe_frame_count())
                 if c_codec.ttb_can_probe_frame_id(i) == frame.frame_id)
    image = np.zeros(fixture_layout.input_area_bytes, dtype=np.uint8)
    for restart in (False, True):
        sender = FrameSender(frame)
        sender.pack(image)
        if restart:
            sender.restart()
        due = sender.due(image)
        assert due == restart, "unchanged content: due only after a restart"
        assert bool(c_codec.ttb_can_probe_due_after_restart(index, image.ctypes.data, int(restart))) == due
    sender.pack(image)
    assert sender.counter == c_codec.ttb_can_probe_counter_after_restart(index, image.ctypes.data) == 2
