"""Two cores for a lockstep pair: the rig's thread and its soft-PLC.

In lockstep each side spins while the other works, so the pair needs two
cores. Linux tends to wake a process on the core of the process that woke
it, and two spinning processes on one core hand each scan over through the
scheduler: measured on a 2-core VM, 80x real time on one core against
330..390x on two. While a block of scans runs, `separate_cores` pins the
calling thread to the core it is on and the peer to another one; after the
block the thread's own mask is restored (the peer stays where it is until
the thread next lands on its core). Where the platform has no affinity
calls, or only one core is allowed, it does nothing.
"""
from __future__ import annotations

import ctypes
import os
from contextlib import contextmanager
from typing import Iterator


def _sched_getcpu():
    try:
        function = ctypes.CDLL(None).sched_getcpu
    except (AttributeError, OSError):
        return None
    function.restype = ctypes.c_int
    function.argtypes = []
    return function


_GETCPU = _sched_getcpu()


class CorePair:
    """Keeps the calling thread and process `peer_pid` on different cores during `separate_cores()`."""

    def __init__(self, peer_pid: int) -> None:
        self.peer_pid = peer_pid
        self.peer_cpu: int | None = None
        try:
            self._cpus = sorted(os.sched_getaffinity(0))
        except (AttributeError, OSError):
            self._cpus = []
        self.enabled = _GETCPU is not None and hasattr(os, "sched_setaffinity") and len(self._cpus) >= 2

    @contextmanager
    def separate_cores(self) -> Iterator[None]:
        if not self.enabled:
            yield
            return
        original = None
        try:
            cpu = _GETCPU()
            original = os.sched_getaffinity(0)
            os.sched_setaffinity(0, {cpu})
            if self.peer_cpu is None or self.peer_cpu == cpu:
                self.peer_cpu = next(other for other in self._cpus if other != cpu)
                os.sched_setaffinity(self.peer_pid, {self.peer_cpu})
        except (OSError, StopIteration):
            pass  # an affinity refused (a restricted container, a peer gone): the pair just runs slower
        try:
            yield
        finally:
            if original is not None:
                try:
                    os.sched_setaffinity(0, original)
                except OSError:
                    pass
