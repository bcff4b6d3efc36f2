"""The application of plc/ against the faithful plant, on every backend present."""
from __future__ import annotations

import pytest

from sil.plc import PlcLibrary
from tools.backends.pipeline import build_library


@pytest.fixture
def app(backend: str) -> PlcLibrary:
    """The application built by `backend`, a private copy per test (its own state)."""
    built = build_library(backend)
    return PlcLibrary(built.path, built.layout, private=True)


@pytest.fixture(params=["inproc", "shm", "can"])
def app_through(request, app, backend):
    """The application in process, through the soft-PLC over shared memory, and over CAN (the
    restart tests: a power cycle of the PLC alone keeps its RETAIN variables on every transport)."""
    if request.param == "inproc":
        yield app
        return
    from tools.iomap.runtime import open_plc

    with open_plc(request.param, build_library(backend)) as transport:
        yield transport
