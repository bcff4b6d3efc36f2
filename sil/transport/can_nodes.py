"""The two CAN nodes of the image, on python-can buses, and the faults a bus can have.

BenchNode: the bench's I/O node (the plant's side; the rig): sends the
input frames that are due, then SYNC; takes the PLC's frames, checks them,
writes their signals into the rig's output image. A PLC frame it did not
accept in a cycle leaves its outputs as they were; after `watchdog_scans`
without one they go to their `on_fault` value (zero, as a terminal's
watchdog does, unless the definition says otherwise).

PlcGateway: the PLC side's CAN node when the PLC is a library in this
process (python-can's virtual bus is per process): takes the bench's
frames up to SYNC, checks them, writes their signals into the PLC's input
image; on SYNC closes the cycle (stale frames set their comm-status bit
and keep or substitute their signals), runs one scan, sends its frames.

A warm restart between two cycles: the bench sends the control frame,
the PLC node restarts the PLC (RETAIN variables and clock kept), sends its
boot-up message and, in the next cycle, every one of its frames; its input
image, frame checks and counters run on (the terminals were not restarted).

FaultPlan: frames to lose, delay (sent after SYNC: they arrive a cycle
late), repeat (the previous transmission again instead of the new one) or
corrupt (one payload bit flipped, CRC left as it was), at given scans.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import can
import numpy as np

from sil.errors import ConfigurationError, PeerLostError
from sil.io.canmap import (ACCEPTED, BOOT_UP_DATA, BOOT_UP_ID, CONTROL_ID, CONTROL_WARM_RESTART, SYNC_BYTES, CanMap,
                           FrameMap, FrameMonitor, FrameSender, control_command, control_data)

FAULT_KINDS = ("lose", "delay", "repeat", "corrupt")


@dataclass
class FaultPlan:
    """Scheduled bus faults: (frame name, scan) -> kind."""

    faults: dict[tuple[str, int], str] = field(default_factory=dict)
    injected: list[tuple[int, str, str]] = field(default_factory=list)  # (scan, frame, kind), as they happened

    def add(self, frame: str, kind: str, scan: int, count: int = 1) -> None:
        if kind not in FAULT_KINDS:
            raise ConfigurationError(f"unknown bus fault {kind!r}; valid: {', '.join(FAULT_KINDS)}")
        for offset in range(count):
            self.faults[(frame, scan + offset)] = kind

    def take(self, frame: str, scan: int) -> str | None:
        kind = self.faults.pop((frame, scan), None)
        if kind is not None:
            self.injected.append((scan, frame, kind))
        return kind


class _Sender:
    """Sends one node's frames, with its fault plan."""

    def __init__(self, bus: can.BusABC, frames: tuple[FrameMap, ...], plan: FaultPlan, fd: bool) -> None:
        self.bus, self.plan, self.fd = bus, plan, fd
        self.senders = [FrameSender(frame) for frame in frames]
        self.last_sent: dict[int, bytes] = {}
        self.delayed: list[can.Message] = []

    def send_due(self, image: np.ndarray, scan: int, slow_first: bool = False) -> None:
        senders = sorted(self.senders, key=lambda s: s.frame.cycle_scans <= 1) if slow_first else self.senders
        for sender in senders:
            if sender.due(image):
                self._send(sender, image, scan)

    def _send(self, sender: FrameSender, image: np.ndarray, scan: int) -> None:
        frame = sender.frame
        kind = self.plan.take(frame.frame.name, scan)
        if kind == "repeat" and frame.frame_id in self.last_sent:
            data = self.last_sent[frame.frame_id]  # the old frame again; the new data never leaves
            sender.scans_since_sent = 0
        else:
            data = sender.pack(image)
            self.last_sent[frame.frame_id] = data
        if kind == "lose":
            return
        if kind == "corrupt":
            flipped = bytearray(data)
            flipped[0] ^= 0x01  # a payload bit; the CRC byte stays as it was
            data = bytes(flipped)
        message = self._message(frame.frame_id, data)
        if kind == "delay":
            self.delayed.append(message)
        else:
            self.bus.send(message)

    def release_delayed(self) -> None:
        for message in self.delayed:
            self.bus.send(message)
        self.delayed.clear()

    def _message(self, frame_id: int, data: bytes) -> can.Message:
        return can.Message(arbitration_id=frame_id, data=data, is_extended_id=False, is_fd=self.fd and len(data) > 8,
                           bitrate_switch=self.fd and len(data) > 8)


class _Receiver:
    """Checks one node's incoming frames and closes its cycles."""

    def __init__(self, frames: tuple[FrameMap, ...]) -> None:
        self.monitors = {frame.frame_id: FrameMonitor(frame) for frame in frames}

    def take(self, message: can.Message, image: np.ndarray) -> bool:
        """True when the message was one of ours and accepted."""
        monitor = self.monitors.get(message.arbitration_id)
        if monitor is None or message.is_extended_id:
            return False
        if monitor.receive(bytes(message.data)) == ACCEPTED:
            monitor.frame.unpack(bytes(message.data), image)
            return True
        return False

    def end_cycle(self) -> list[FrameMap]:
        return [monitor.frame for monitor in self.monitors.values() if monitor.end_cycle()]


class BenchNode:
    """The bench's side of the bus (the rig)."""

    def __init__(self, bus: can.BusABC, can_map: CanMap, plan: FaultPlan, watchdog_scans: int, fd: bool) -> None:
        self.bus, self.map, self.plan, self.watchdog_scans = bus, can_map, plan, watchdog_scans
        self.sender = _Sender(bus, can_map.bench_frames, plan, fd)
        self.receiver = _Receiver(can_map.plc_frames)
        self.stale_scans = {frame.frame_id: 0 for frame in can_map.plc_frames}
        self.cyclic_ids = {frame.frame_id for frame in can_map.plc_frames if frame.cycle_scans <= 1}
        self.held: list[can.Message] = []  # frames that came while waiting for a boot-up, taken next cycle

    def restart_plc(self, timeout_s: float, serve=None) -> bool:
        """Send the warm-restart control frame; True once the PLC node's boot-up came within timeout_s.

        serve: runs the PLC node in between (the virtual bus's gateway, in this process)."""
        self.bus.send(can.Message(arbitration_id=CONTROL_ID, data=control_data(CONTROL_WARM_RESTART),
                                  is_extended_id=False))
        if serve is not None:
            serve(timeout_s)
        while True:
            message = self.bus.recv(timeout=timeout_s)
            if message is None:
                return False
            if message.arbitration_id == BOOT_UP_ID and not message.is_extended_id:
                return True
            self.held.append(message)

    def send_inputs(self, image_in: np.ndarray, scan: int) -> None:
        self.sender.send_due(image_in, scan)
        cycle = scan & 0xFFFF_FFFF
        self.bus.send(can.Message(arbitration_id=self.map.sync_id, data=cycle.to_bytes(SYNC_BYTES, "little"),
                                  is_extended_id=False))
        self.sender.release_delayed()

    def receive_outputs(self, image_out: np.ndarray, timeout_s: float, wait: bool) -> int:
        """Take the PLC's frames of this cycle; returns how many arrived at all.

        wait: block (up to timeout_s) until every cyclic PLC frame was accepted (a
        separate PLC process); else take what is queued (the gateway already answered)."""
        awaited = set(self.cyclic_ids) if wait else set()
        arrived = 0
        while True:
            if self.held:
                message = self.held.pop(0)
            else:
                message = self.bus.recv(timeout=timeout_s if awaited else 0.0)
            if message is None:
                break
            arrived += 1
            if self.receiver.take(message, image_out):
                awaited.discard(message.arbitration_id)
        for frame in self.receiver.end_cycle():  # stale: the outputs hold ...
            self.stale_scans[frame.frame_id] += 1
            if self.stale_scans[frame.frame_id] >= self.watchdog_scans:
                frame.apply_fault(image_out)  # ... until the terminal's watchdog drops them to their fault value
        for frame in self.map.plc_frames:
            if self.receiver.monitors[frame.frame_id].scans_since_accepted == 0:
                self.stale_scans[frame.frame_id] = 0
        return arrived


class PlcGateway:
    """The PLC side's CAN node around a PLC library in this process."""

    def __init__(self, bus: can.BusABC, can_map: CanMap, library, plan: FaultPlan, fd: bool) -> None:
        self.bus, self.map, self.library, self.plan = bus, can_map, library, plan
        self.sender = _Sender(bus, can_map.plc_frames, plan, fd)
        self.receiver = _Receiver(can_map.bench_frames)
        self.image_in = np.zeros_like(library.input_image)
        self.image_out = np.zeros_like(library.output_image)
        self.comm_status: list[int] = []  # per scan, what the PLC read in its comm-status input
        self.scan = 0

    def reset(self) -> None:
        self.library.init()
        self.image_in[:] = 0
        self.image_out[:] = 0
        self.receiver = _Receiver(self.map.bench_frames)
        self.sender = _Sender(self.bus, self.map.plc_frames, self.plan, self.sender.fd)
        self.comm_status.clear()
        self.scan = 0

    def run_cycle(self, timeout_s: float) -> None:
        """Take frames up to SYNC, then scan and answer."""
        self._take_until(self.map.sync_id, timeout_s, "SYNC")
        stale_bits = 0
        for frame in self.receiver.end_cycle():
            stale_bits |= 1 << frame.index
            frame.apply_fault(self.image_in)
        self.map.write_comm_status(self.image_in, stale_bits)
        self.comm_status.append(stale_bits)
        self.library.step_function(self.image_in.ctypes.data, self.image_out.ctypes.data)
        self.sender.send_due(self.image_out, self.scan, slow_first=True)
        self.scan += 1

    def serve_control(self, timeout_s: float) -> None:
        """Take frames up to the bench's control frame (carried out on the way)."""
        self._take_until(CONTROL_ID, timeout_s, "control frame")

    def _take_until(self, frame_id: int, timeout_s: float, what: str) -> None:
        while True:
            message = self.bus.recv(timeout=timeout_s)
            if message is None:
                raise PeerLostError(f"the PLC gateway saw no {what} within {timeout_s:g} s (scan {self.scan})")
            if message.is_extended_id:
                continue
            if message.arbitration_id == CONTROL_ID:
                self._control(bytes(message.data))
            elif message.arbitration_id != self.map.sync_id:
                self.receiver.take(message, self.image_in)
            if message.arbitration_id == frame_id:
                return

    def _control(self, data: bytes) -> None:
        if control_command(data) != CONTROL_WARM_RESTART:
            return  # not for this node, or a command it does not know: no boot-up, the bench times out
        self.library.warm_restart()
        self.image_out[:] = 0
        for sender in self.sender.senders:
            sender.restart()
        self.bus.send(can.Message(arbitration_id=BOOT_UP_ID, data=BOOT_UP_DATA, is_extended_id=False))
