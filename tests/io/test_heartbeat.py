"""The bench heartbeat counts up by one per scan and wraps at its type's range."""
from __future__ import annotations

import numpy as np

from sil.io.codec import TYPE_CODES, build_codec, encode_inputs, read_raw, write_raw


def test_the_bench_heartbeat_counts_every_scan_and_wraps(fixture_layout):
    codec = build_codec(fixture_layout, ("pos_ext_mm", "pos_int_mm"), ("valve_ext_pct", "valve_int_pct"))
    slot = fixture_layout.slot("BenchHeartbeat")
    image = np.zeros(fixture_layout.input_area_bytes, dtype=np.uint8)
    write_raw(image, slot.offset, TYPE_CODES["UINT"], 65533.0)
    beats = []
    for _ in range(4):
        encode_inputs(codec.encode_table, codec.encode_rows, np.zeros(2), image, 0.0)
        beats.append(read_raw(image, slot.offset, TYPE_CODES["UINT"]))
    assert beats == [65534.0, 65535.0, 0.0, 1.0]
    status = fixture_layout.slot("CommStatus")
    assert read_raw(image, status.offset, TYPE_CODES["WORD"]) == 0.0, "the rig never writes the comm-status"
