"""can: the image over CAN frames (python-can), as the DBC describes them.

Two set-ups, chosen by `interface` ("auto" picks the first where possible):

- "socketcan": a SocketCAN vcan interface exists here. The PLC's CAN node
  is the soft-PLC process itself (`ttb-softplc --can vcan0`), the bench's
  node the rig (python-can on SocketCAN).
- "virtual": python-can's virtual bus (in this process only): the PLC side's
  CAN gateway (sil/transport/can_nodes.py) runs the PLC library here.

Either way, per scan the rig's bench node sends the input frames that are
due and SYNC; the PLC node checks them, scans and answers; the bench node
checks the answer. This runs in Python per scan (slower than shm), through
the Python callback the compiled loop calls by address. `warm_restart()`
sends the bench's control frame between two cycles and waits for the PLC
node's boot-up message (sil/io/canmap.py); `init()` is a cold start (a
fresh soft-PLC process on SocketCAN).

Faults: `inject(frame, kind, at_scan, count)` loses, delays, repeats or
corrupts a frame; the PLC side sees a stale input frame in its comm-status
input (`comm_status_log` records it per scan on the virtual bus).
`capture=True` records every frame on the bus (`captured()`).
"""
from __future__ import annotations

import os
import select
import subprocess
import tempfile
from itertools import count
from pathlib import Path

import can
import numpy as np

from sil.errors import ConfigurationError, PeerLostError, TransportError
from sil.io import ImageLayout
from sil.io.canmap import CanMap, build_can_map
from sil.plc import PlcLibrary
from sil.transport.base import DEFAULT_TIMEOUT_S, SoftPlcRuntime, Transport
from sil.transport.can_nodes import BenchNode, FaultPlan, PlcGateway

INTERFACES = ("auto", "virtual", "socketcan")
DEFAULT_WATCHDOG_MS = 100  # an output terminal's watchdog: outputs drop to their fault value after this
ARPHRD_CAN = "280"  # /sys/class/net/<if>/type of a CAN interface
READY_TIMEOUT_S = 10.0
_channels = count(1)


def vcan_interfaces() -> list[str]:
    """SocketCAN virtual interfaces of this host (none where there is no SocketCAN)."""
    root = Path("/sys/class/net")
    if not root.is_dir():
        return []
    found = []
    for entry in sorted(root.iterdir()):
        try:
            is_can = (entry / "type").read_text().strip() == ARPHRD_CAN
        except OSError:
            continue
        if is_can and entry.name.startswith("vcan"):
            found.append(entry.name)
    return found


class CanTransport(Transport):
    name = "can"

    def __init__(self, layout: ImageLayout, library_path: Path | str | None = None, library: PlcLibrary | None = None,
                 interface: str = "auto", channel: str | None = None, runtime: SoftPlcRuntime | None = None,
                 timeout_s: float = DEFAULT_TIMEOUT_S, watchdog_ms: int = DEFAULT_WATCHDOG_MS,
                 capture: bool = False) -> None:
        super().__init__(layout, layout.definition.task_period_ms * 1_000_000, timeout_s)
        self.map: CanMap = build_can_map(layout)
        self.fd = layout.definition.can.fd
        self.interface, self.channel = self._choose(interface, channel, runtime)
        self.library_path = Path(library_path) if library_path is not None else None
        self.runtime = runtime
        self.watchdog_scans = max(1, watchdog_ms // layout.definition.task_period_ms)
        self.faults_in, self.faults_out = FaultPlan(), FaultPlan()
        self.gateway: PlcGateway | None = None
        self.process: subprocess.Popen | None = None
        self._resources["buses"] = []
        try:
            self._open_nodes(library, capture)
        except BaseException:
            self._closed = True
            self._finalizer()  # no bus or process left behind
            raise

    def _open_nodes(self, library: PlcLibrary | None, capture: bool) -> None:
        layout = self.layout
        self._monitor = self._bus() if capture else None
        if self._monitor is not None:
            self._resources["buses"].append(self._monitor)
        self._captured: list[can.Message] = []
        self.bench = BenchNode(self._bus(), self.map, self.faults_in, self.watchdog_scans, self.fd)
        self._resources["buses"].append(self.bench.bus)
        if self.interface == "virtual":
            if library is None:
                if self.library_path is None:
                    raise ConfigurationError("the can transport needs the PLC library (or its path)")
                library = PlcLibrary(self.library_path, layout, private=True)
            library_layout_hash = library.layout.layout_hash
            if library_layout_hash != layout.layout_hash:
                raise ConfigurationError("the PLC library was built for another layout than the CAN map's")
            plc_bus = self._bus()
            self._resources["buses"].append(plc_bus)
            self.gateway = PlcGateway(plc_bus, self.map, library, self.faults_out, self.fd)
        else:
            if self.library_path is None:
                raise ConfigurationError("the can transport on SocketCAN needs the PLC library's path")
            self._start_node()

    @classmethod
    def open(cls, library_path: Path | str | None, layout: ImageLayout, **options) -> "CanTransport":
        return cls(layout, library_path=library_path, **options)

    def _choose(self, interface: str, channel: str | None, runtime: SoftPlcRuntime | None) -> tuple[str, str]:
        if interface not in INTERFACES:
            raise ConfigurationError(f"unknown CAN interface {interface!r}; valid: {', '.join(INTERFACES)}")
        found = vcan_interfaces()
        if interface == "auto":
            interface = "socketcan" if found and runtime is not None else "virtual"
        if interface == "socketcan":
            if runtime is None:
                raise ConfigurationError("the PLC's CAN node on SocketCAN is the soft-PLC: give its runtime")
            channel = channel or (found[0] if found else None)
            if channel is None:
                raise ConfigurationError("no SocketCAN vcan interface on this host; use interface='virtual'")
            return interface, channel
        # a channel name of our own: another rig in this process is on another bus
        return interface, channel or f"ttb-can-{os.getpid()}-{next(_channels)}"

    def _bus(self) -> can.BusABC:
        if self.interface == "virtual":
            return can.Bus(interface="virtual", channel=self.channel, receive_own_messages=False)
        return can.Bus(interface="socketcan", channel=self.channel, fd=self.fd)

    # -- the soft-PLC as CAN node (SocketCAN) ---------------------------------------
    def _start_node(self) -> None:
        self._stop_node()
        logs = tempfile.TemporaryFile(mode="w+")
        command = [str(self.runtime.executable), "--library", str(self.library_path), "--can", self.channel,
                   "--owner", str(os.getpid())]
        self.process = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=logs,
                                        text=True)
        self._resources["process"] = self.process
        self._resources["logs"] = logs
        # "ready <interface>" once bound; a node that says nothing must not hang the rig
        ready, _, _ = select.select([self.process.stdout], [], [], READY_TIMEOUT_S)
        line = self.process.stdout.readline() if ready else ""
        if not line.startswith("ready"):
            self.process.kill()
            logs.seek(0)
            why = logs.read().strip() or f"no answer within {READY_TIMEOUT_S:g} s"
            raise TransportError(f"the soft-PLC CAN node did not start on {self.channel}: {why}")

    def _stop_node(self) -> None:
        process = self._resources.pop("process", None)
        if process is not None and process.poll() is None:
            process.terminate()
            try:
                process.wait(timeout=2.0)
            except subprocess.TimeoutExpired:
                process.kill()

    # -- faults and capture ------------------------------------------------------------
    def inject(self, frame: str, kind: str, at_scan: int, count: int = 1) -> None:
        """Lose / delay / repeat / corrupt `frame` at scan at_scan (and the count - 1 after)."""
        names = {f.frame.name: f for f in self.map.frames}
        if frame not in names:
            raise ConfigurationError(f"no CAN frame {frame!r}; frames: {', '.join(names)}")
        if names[frame].frame.sender == "plc" and self.gateway is None:
            raise ConfigurationError("PLC frames are sent by the soft-PLC process here: inject on bench frames")
        plan = self.faults_in if names[frame].frame.sender == "bench" else self.faults_out
        plan.add(frame, kind, at_scan, count)

    @property
    def comm_status_log(self) -> list[int]:
        """The comm-status the PLC read, per scan since init (the virtual bus's gateway only)."""
        if self.gateway is None:
            raise TransportError("the comm-status log is kept by the in-process gateway (virtual bus) only")
        return self.gateway.comm_status

    def captured(self) -> list[can.Message]:
        """Every frame seen on the bus so far (capture=True)."""
        if self._monitor is None:
            raise ConfigurationError("open the can transport with capture=True to record frames")
        while True:
            message = self._monitor.recv(timeout=0.0)
            if message is None:
                return list(self._captured)
            self._captured.append(message)

    # -- Transport hooks ---------------------------------------------------------------
    def _init_internal(self) -> None:
        for bus in self._resources["buses"]:
            while bus.recv(timeout=0.0) is not None:  # nothing from before the cold start
                pass
        self._captured.clear()
        self.bench = BenchNode(self.bench.bus, self.map, self.faults_in, self.watchdog_scans, self.fd)
        if self.gateway is not None:
            self.gateway.reset()
        else:
            self._start_node()  # a fresh process is a cold start

    def _warm_restart_internal(self) -> None:
        # the control frame between two cycles; the PLC node answers with its boot-up message
        serve = self.gateway.serve_control if self.gateway is not None else None
        if not self.bench.restart_plc(self.timeout_s, serve):
            returncode = self.process.poll() if self.process else None
            how = f"exited ({returncode})" if returncode is not None else f"sent no boot-up within {self.timeout_s:g} s"
            raise PeerLostError(f"the PLC's CAN node on {self.channel} {how} after the warm-restart request "
                                f"(scan {self.scans})")

    def _exchange_internal(self, image_in: np.ndarray, image_out: np.ndarray) -> None:
        scan = self.scans
        self.bench.send_inputs(image_in, scan)
        if self.gateway is not None:
            self.gateway.run_cycle(self.timeout_s)
        arrived = self.bench.receive_outputs(image_out, self.timeout_s, wait=self.gateway is None)
        if self.gateway is None and arrived == 0:
            returncode = self.process.poll() if self.process else None
            how = f"exited ({returncode})" if returncode is not None else f"sent nothing within {self.timeout_s:g} s"
            raise PeerLostError(f"the soft-PLC CAN node on {self.channel} {how} at scan {scan}")

    @staticmethod
    def _release(resources: dict) -> None:
        process = resources.get("process")
        if process is not None and process.poll() is None:
            process.terminate()
            try:
                process.wait(timeout=2.0)
            except subprocess.TimeoutExpired:
                process.kill()
        for bus in resources.get("buses", []):
            bus.shutdown()
        logs = resources.get("logs")
        if logs is not None:
            logs.close()
