"""The one plant signature the rig drives (after python-control's updfcn).

A plant is a set of numba-compiled functions over flat float64 arrays, so
the lockstep loop can call it without returning to Python each scan:

    step(x, u, p, dt_s)        advance the state x in place by one scan of
                               dt_s seconds (sub-steps are the plant's own)
    output(x, u, p, t_s, y)    write the plant's signals into y

u holds the plant inputs named by `inputs` (physical units: valve commands
in %, flags as 0.0/1.0), y the outputs named by `outputs` (true physical
quantities and what the sensors see, in the units their names carry), p the
parameter vector from the model's parameter dataclass.

The rig's compiled loop calls the two kernels by address, through C-callable
wrappers with the signatures below, so the loop is compiled (and cached)
once for every plant. A plant module defines them next to its kernels:

    @cfunc(STEP_SIGNATURE, cache=True)
    def step_c(x, nx, u, nu, p, n_p, dt_s):
        step(carray(x, nx), carray(u, nu), carray(p, n_p), dt_s)

    @cfunc(OUTPUT_SIGNATURE, cache=True)
    def output_c(x, nx, u, nu, p, n_p, t_s, y, ny):
        output(carray(x, nx), carray(u, nu), carray(p, n_p), t_s, carray(y, ny))
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numba import types

_VECTOR = types.CPointer(types.float64)
STEP_SIGNATURE = types.void(_VECTOR, types.intp, _VECTOR, types.intp, _VECTOR, types.intp, types.float64)
OUTPUT_SIGNATURE = types.void(_VECTOR, types.intp, _VECTOR, types.intp, _VECTOR, types.intp, types.float64,
                              _VECTOR, types.intp)


@dataclass(frozen=True)
class PlantModel:
    """A plant ready for the rig: names, parameters, initial state, kernels."""

    name: str
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    params: np.ndarray
    x0: np.ndarray
    step: Any  # njit kernel step(x, u, p, dt_s)
    output: Any  # njit kernel output(x, u, p, t_s, y)
    step_c: Any  # numba cfunc wrapping step (STEP_SIGNATURE)
    output_c: Any  # numba cfunc wrapping output (OUTPUT_SIGNATURE)
    input_defaults: np.ndarray | None = None  # inputs at rest (None: all 0.0)

    def default_inputs(self) -> np.ndarray:
        """A fresh input vector at the plant's rest values."""
        if self.input_defaults is None:
            return np.zeros(len(self.inputs))
        return np.array(self.input_defaults, dtype=float)

    def input_index(self, name: str) -> int:
        return _index(self.inputs, name, f"plant {self.name!r} has no input")

    def output_index(self, name: str) -> int:
        return _index(self.outputs, name, f"plant {self.name!r} has no output")


def _index(names: tuple[str, ...], name: str, what: str) -> int:
    try:
        return names.index(name)
    except ValueError:
        raise KeyError(f"{what} {name!r}; it has: {', '.join(names)}") from None
