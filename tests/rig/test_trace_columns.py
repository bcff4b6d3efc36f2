"""The trace keeps the image areas as bytes and decodes a signal when it is read: what it
gives must be what the PLC read and wrote, scan by scan, whichever way it is read."""
from __future__ import annotations

import numpy as np
import pytest

from sil.io.codec import TYPE_CODES, read_raw
from sil.plc import PlcLibrary
from sil.scenarios.bench import bench_rig, tension
from sil.trace import BOOL_DTYPE, ImageColumns, Trace
from tools.backends import build_library


@pytest.fixture(scope="module")
def rig():
    built = build_library()
    rig = bench_rig(PlcLibrary(built.path, built.layout, private=True))
    rig.run(0.5)
    tension(rig, timeout_s=2.0)  # the approach: positions, pressures and commands all move
    return rig


def test_every_image_column_is_the_raw_value_of_its_slot_in_every_scan(rig):
    trace = rig.trace
    for rows, slots, prefix in ((rig._input_rows, rig.layout.inputs, "in."), (rig._output_rows, rig.layout.outputs, "")):
        for scan in (0, len(trace) // 2, len(trace) - 1):
            for slot in slots:
                raw = read_raw(rows[scan], slot.offset, TYPE_CODES[slot.signal.iec_type])
                assert trace[prefix + slot.signal.name][scan] == raw, (slot.signal.name, scan)


def test_data_holds_the_same_values_as_the_columns(rig):
    trace = rig.trace
    data = trace.data
    assert data.shape == (len(trace), 1 + len(trace.names))
    for column, name in enumerate(trace.names, start=1):
        assert np.array_equal(data[:, column], trace[name]), name


def test_a_window_is_the_scans_between_its_bounds(rig):
    trace = rig.trace
    t = trace.t_s
    for start, stop in ((0.0, 0.1), (0.3005, 0.7), (1.0, np.inf), (5.0, 6.0), (0.2, 0.2)):
        window = trace.window(start, stop)
        keep = (t >= start - 1e-12) & (t < stop - 1e-12)
        assert np.array_equal(window.t_s, t[keep]), (start, stop)
        assert np.array_equal(window["PlcHeartbeat"], trace["PlcHeartbeat"][keep])
        assert np.array_equal(window["pos_ext_mm"], trace["pos_ext_mm"][keep])


def test_decimated_keeps_every_nth_row_in_arrays_of_its_own(rig):
    trace = rig.trace
    decimated = trace.decimated(10)
    assert np.array_equal(decimated.data, trace.data[::10])
    assert not np.shares_memory(decimated.t_s, trace.t_s)


def test_a_trace_whose_image_columns_do_not_match_its_names_is_refused():
    block = ImageColumns(("Flag",), np.zeros((3, 1), dtype=np.uint8), (0,), (BOOL_DTYPE,))
    with pytest.raises(ValueError, match="Flag"):
        Trace(("a", "Other"), np.zeros((3, 2)), (block,))
    assert Trace(("a", "Flag"), np.zeros((3, 2)), (block,))["Flag"].tolist() == [0.0, 0.0, 0.0]
