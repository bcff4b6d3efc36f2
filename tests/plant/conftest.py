"""Shared helpers of the plant tests: parameter sets and short open-loop runs."""
from __future__ import annotations

import numpy as np
import pytest

from sil.plant import PlantParams, robust_params
from sil.plant.model import INPUTS, OUTPUTS, default_inputs
from sil.plant.params import to_vector
from sil.plant.simulate import run_scans

SCAN_S = 1e-3


@pytest.fixture(scope="session")
def default_params() -> PlantParams:
    return PlantParams()


@pytest.fixture(scope="session", params=["default", "robust"])
def any_params(request) -> PlantParams:
    """Each parameter set in turn: the bench, and the deliberately different one."""
    return PlantParams() if request.param == "default" else robust_params()


def inputs(**values: float) -> np.ndarray:
    """A plant input vector at rest (model.default_inputs) but for the named inputs."""
    u = default_inputs()
    for name, value in values.items():
        u[INPUTS.index(name)] = value
    return u


def run(params: PlantParams, x: np.ndarray, u: np.ndarray, seconds: float, p: np.ndarray | None = None,
        names: tuple[str, ...] = OUTPUTS) -> dict[str, np.ndarray]:
    """Run with constant inputs, one row per scan; returns the named outputs (x advances in place)."""
    p = to_vector(params) if p is None else p
    record = np.array([OUTPUTS.index(n) for n in names], dtype=np.int64)
    n = int(round(seconds / SCAN_S))
    log = np.zeros((n, record.size))
    run_scans(x, u, p, SCAN_S, n, 0.0, record, 1, log)
    return {name: log[:, j] for j, name in enumerate(names)}
