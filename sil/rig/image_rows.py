"""Rows of image bytes <-> raw values per slot, vectorised over scans.

The rig keeps the input and output images of every scan as bytes
(sil/rig/loop.py); the trace decodes a signal's column from them only when
it is read (sil/trace.py ImageColumns); a replay turns those columns back
into images. Raw values are the ones
`sil.io.codec.read_raw` gives (BOOL as 0.0 / 1.0); slots are little-endian,
as the codec writes them.
"""
from __future__ import annotations

import numpy as np

from sil.io.layout import SignalSlot
from sil.trace import BOOL_DTYPE, ImageColumns, raw_column

RAW_DTYPES = {"BOOL": "<u1", "SINT": "<i1", "INT": "<i2", "DINT": "<i4", "LINT": "<i8", "USINT": "<u1",
              "BYTE": "<u1", "UINT": "<u2", "WORD": "<u2", "UDINT": "<u4", "DWORD": "<u4", "ULINT": "<u8",
              "LWORD": "<u8", "REAL": "<f4", "LREAL": "<f8"}


def slot_dtype(slot: SignalSlot) -> np.dtype:
    return np.dtype(RAW_DTYPES[slot.signal.iec_type])


def slot_values(images: np.ndarray, slot: SignalSlot) -> np.ndarray:
    """One slot's raw values (float64) over rows of image bytes."""
    return raw_column(images, slot.offset, _column_dtype(slot))


def image_columns(names: tuple[str, ...], images: np.ndarray, slots: tuple[SignalSlot, ...]) -> ImageColumns:
    """The trace's columns of these slots (named `names`), over rows of image bytes."""
    return ImageColumns(tuple(names), images, tuple(slot.offset for slot in slots),
                        tuple(_column_dtype(slot) for slot in slots))


def _column_dtype(slot: SignalSlot) -> str:
    return BOOL_DTYPE if slot.signal.iec_type == "BOOL" else RAW_DTYPES[slot.signal.iec_type]


def slot_bytes(raw: np.ndarray, slot: SignalSlot) -> np.ndarray:
    """The bytes (rows of the slot's size) that hold these raw values: the inverse of slot_values."""
    if slot.signal.iec_type == "BOOL":
        return (np.asarray(raw) != 0.0).astype(np.uint8).reshape(-1, 1)
    dtype = slot_dtype(slot)
    return np.ascontiguousarray(np.asarray(raw).astype(dtype)).view(np.uint8).reshape(-1, dtype.itemsize)


def images_from_columns(columns: dict[str, np.ndarray], slots: tuple[SignalSlot, ...], area_bytes: int) -> np.ndarray:
    """Rows of image bytes from raw values per signal name (every slot must be given)."""
    scans = len(next(iter(columns.values()))) if columns else 0
    images = np.zeros((scans, area_bytes), dtype=np.uint8)
    for slot in slots:
        size = slot_dtype(slot).itemsize
        images[:, slot.offset:slot.offset + size] = slot_bytes(columns[slot.signal.name], slot)
    return images
