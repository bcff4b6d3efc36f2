"""A run's trace: named signals sampled once per scan (after python-control's
TimeResponseData: results as objects with named signals that export and
plot themselves).

The rig writes a scan's plant signals as float64 and its I/O image areas as
the bytes the PLC saw (`ImageColumns`); a signal of an image area is decoded
into a float64 column only when it is read, so a long run's trace costs
about half the memory, and a scenario that looks at a few signals decodes
only those. `data` gives every column as one array (decoded once).
"""
from __future__ import annotations

import csv
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

BOOL_DTYPE = "?"  # ImageColumns' dtype of a BOOL: one byte, any non-zero value is TRUE
_TIME_EPS_S = 1e-12  # window bounds: a scan at exactly the bound belongs to the later window


@dataclass(frozen=True)
class ImageColumns:
    """Trace columns kept as the raw bytes of an image area, one row of bytes per scan."""

    names: tuple[str, ...]
    images: np.ndarray  # (scans, area bytes) uint8
    offsets: tuple[int, ...]  # byte offset of each signal in a row
    dtypes: tuple[str, ...]  # numpy dtype of each raw value (little-endian), BOOL_DTYPE for a BOOL

    def column(self, index: int) -> np.ndarray:
        """The raw values (float64) of signal `index` over every row."""
        return raw_column(self.images, self.offsets[index], self.dtypes[index])

    def rows(self, index: slice) -> "ImageColumns":
        return replace(self, images=self.images[index])


def raw_column(images: np.ndarray, offset: int, dtype: str) -> np.ndarray:
    """One value per row of image bytes, as float64 (BOOL as 0.0 / 1.0)."""
    if dtype == BOOL_DTYPE:
        return (images[:, offset] != 0).astype(np.float64)
    raw_type = np.dtype(dtype)
    raw = np.ascontiguousarray(images[:, offset:offset + raw_type.itemsize]).view(raw_type)[:, 0]
    return raw.astype(np.float64)


class Trace:
    """Columns: `t_s`, then the signals in `names`, one row per scan.

    `data` holds t_s and the leading signals as float64 (shape (scans, 1 +
    leading)); `images` the trailing signals as image bytes, in the order of
    `names`. t_s never decreases (windows are found by bisection).
    """

    def __init__(self, names: tuple[str, ...], data: np.ndarray, images: tuple[ImageColumns, ...] = ()) -> None:
        self.names = tuple(names)
        self._dense = data
        self._images = tuple(images)
        leading = data.shape[1] - 1
        tail = tuple(name for block in self._images for name in block.names)
        if leading + len(tail) != len(self.names) or self.names[leading:] != tail:
            raise ValueError(f"a trace of {len(self.names)} signals got {leading} float columns and image columns "
                             f"{', '.join(tail) or 'none'}")
        self._where: dict[str, tuple[int, int]] = {name: (-1, k) for k, name in enumerate(self.names[:leading])}
        for number, block in enumerate(self._images):
            self._where |= {name: (number, k) for k, name in enumerate(block.names)}
        self._decoded: dict[str, np.ndarray] = {}
        self._data: np.ndarray | None = None if self._images else data

    @property
    def t_s(self) -> np.ndarray:
        return self._dense[:, 0]

    @property
    def data(self) -> np.ndarray:
        """Every column as one float64 array (scans, 1 + len(names))."""
        if self._data is None:
            decoded = [self[name] for block in self._images for name in block.names]
            self._data = np.column_stack([self._dense, *decoded])
        return self._data

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            block, index = self._where[name]
        except KeyError:
            raise KeyError(f"no signal {name!r} in the trace; it has: {', '.join(self.names)}") from None
        if block < 0:
            return self._dense[:, 1 + index]
        if self._data is not None:
            return self._data[:, 1 + self.names.index(name)]
        if name not in self._decoded:
            self._decoded[name] = self._images[block].column(index)
        return self._decoded[name]

    def __len__(self) -> int:
        return self._dense.shape[0]

    def rows(self, index: slice) -> "Trace":
        """The trace of some rows (views of this one's arrays, no copy)."""
        return Trace(self.names, self._dense[index], tuple(block.rows(index) for block in self._images))

    def window(self, start_s: float, stop_s: float = np.inf) -> "Trace":
        """The scans with start_s <= t < stop_s."""
        t = self.t_s
        first = int(np.searchsorted(t, start_s - _TIME_EPS_S, side="left"))
        last = int(np.searchsorted(t, stop_s - _TIME_EPS_S, side="left"))
        return self.rows(slice(first, max(first, last)))

    def decimated(self, every: int) -> "Trace":
        """One row in `every`, in arrays of its own (it does not keep the full trace alive)."""
        index = slice(None, None, every)
        return Trace(self.names, self._dense[index].copy(),
                     tuple(replace(block, images=block.images[index].copy()) for block in self._images))

    def to_csv(self, path: Path | str) -> Path:
        path = Path(path)
        with path.open("w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(("t_s", *self.names))
            for row in self.data:
                writer.writerow([f"{row[0]:.6f}", *(repr(float(v)) for v in row[1:])])
        return path

    def plot(self, path: Path | str, groups: list[tuple[str, list[str]]]) -> Path:
        """One panel per (title, signal names) group, shared time axis."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(len(groups), 1, sharex=True, figsize=(9, 2.4 * len(groups)), squeeze=False)
        for axis, (title, names) in zip(axes[:, 0], groups):
            for name in names:
                axis.plot(self.t_s, self[name], label=name, linewidth=1.0)
            axis.set_title(title, fontsize=10)
            axis.grid(True, alpha=0.3)
            axis.legend(fontsize=8, loc="best")
        axes[-1, 0].set_xlabel("time [s]")
        fig.tight_layout()
        path = Path(path)
        fig.savefig(path, dpi=110)
        plt.close(fig)
        return path
