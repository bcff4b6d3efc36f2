"""A lockstep pair runs its blocks on two cores, and the rig's thread gets its own mask back."""
from __future__ import annotations

import os
import subprocess
import sys

from sil.transport.affinity import CorePair


def test_the_peer_is_kept_off_the_threads_core_and_the_mask_comes_back():
    peer = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    try:
        before = os.sched_getaffinity(0)
        pair = CorePair(peer.pid)
        if len(before) < 2:  # one core allowed: nothing to separate, and nothing may be changed
            assert not pair.enabled
        with pair.separate_cores():
            if pair.enabled:
                mine = os.sched_getaffinity(0)
                assert len(mine) == 1
                assert os.sched_getaffinity(peer.pid) == {pair.peer_cpu}
                assert pair.peer_cpu not in mine and pair.peer_cpu in before
        assert os.sched_getaffinity(0) == before
    finally:
        peer.kill()
        peer.wait()


def test_a_peer_that_is_gone_does_not_stop_the_block():
    peer = subprocess.Popen([sys.executable, "-c", "pass"])
    peer.wait()
    before = os.sched_getaffinity(0)
    ran = False
    with CorePair(peer.pid).separate_cores():
        ran = True
    assert ran and os.sched_getaffinity(0) == before
