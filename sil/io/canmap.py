"""The process image over CAN: frames, our encoder, CRC and freshness checks.

A frame is 8 bytes (classic CAN) or 12..64 (CAN FD). Signals sit at their
`can_bit` (Intel byte order, least significant bit first) with the width of
their IEC type (BOOL one bit); their bits are the raw image bytes, so a REAL
travels as its IEEE pattern and nothing is rounded on the way. The 4 bits
before the last byte hold a rolling counter (per frame, +1 per
transmission, mod 16: bits 52..55 of a classic frame), the last byte a
CRC-8 (SAE J1850: polynomial 0x1D, initial value 0xFF, final XOR 0xFF) over
the frame id (low byte, high byte) and every other data byte, so a frame
that arrives under the wrong id fails its check too.

The bench (the I/O node: the plant's side) sends its frames, then SYNC
(id `sync_id`, 4 bytes: the cycle number, little endian); the PLC node
scans on SYNC with what it received in that cycle and answers with its
frames. A receiver accepts a frame whose CRC holds and whose counter moved
on by 1..MAX_COUNTER_DELTA (after an outage longer than that many cycles,
any counter: it resynchronises); a frame it did not accept within its cycle is
stale: lost, late (it came after SYNC), repeated (same counter) or corrupt.
The PLC side reports stale input frames in the comm-status input (bit i
for the bench's frame i, in definition order) and keeps or substitutes
their signals as each signal's `on_fault` says.

A frame with `cycle_ms` above the task period is sent when its content
changes and at least every cycle_ms; it is stale when none was accepted
for cycle_ms.

Between two cycles the bench may restart the PLC (after CANopen NMT): a
control frame (id CONTROL_ID, 2 bytes: command, node id; node 0 = every
node) with CONTROL_WARM_RESTART restarts the PLC keeping its RETAIN
variables; the node answers with its boot-up message (BOOT_UP_ID, 1 byte
0) once done, and sends every one of its frames in the next cycle (the
bench's outputs restart at 0), its counters running on.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sil.errors import ConfigurationError
from sil.io.definition import (CAN_BOOT_UP_ID, CAN_CONTROL_ID, CAN_COUNTER_BITS, CAN_PLC_NODE_ID, TYPE_RANGES,
                               CanFrame)
from sil.io.layout import ImageLayout, SignalSlot

SYNC_BYTES = 4
CONTROL_ID, BOOT_UP_ID, PLC_NODE_ID = CAN_CONTROL_ID, CAN_BOOT_UP_ID, CAN_PLC_NODE_ID
CONTROL_BYTES = 2
CONTROL_WARM_RESTART = 0x81  # CANopen NMT's "reset node" command specifier
BOOT_UP_DATA = b"\x00"  # CANopen's boot-up message: state 0
COUNTER_MODULO = 1 << CAN_COUNTER_BITS
MAX_COUNTER_DELTA = 7  # a jump of more than this is an old frame arriving out of order
# verdicts of FrameMonitor.receive
ACCEPTED, CORRUPT, REPEATED, OLD = "accepted", "corrupt", "repeated", "old"
# comm-status: the top bit says the whole image is stale (no fresh inputs at all)
IMAGE_STALE_BIT_FROM_TOP = 1

_CRC_TABLE = []
for _byte in range(256):
    _crc = _byte
    for _ in range(8):
        _crc = ((_crc << 1) ^ 0x1D) & 0xFF if _crc & 0x80 else (_crc << 1) & 0xFF
    _CRC_TABLE.append(_crc)


def control_data(command: int, node: int = PLC_NODE_ID) -> bytes:
    """The payload of the bench's control frame."""
    return bytes((command, node))


def control_command(data: bytes) -> int | None:
    """The command of a control frame for the PLC node (None: not for it, or malformed)."""
    if len(data) != CONTROL_BYTES or data[1] not in (0, PLC_NODE_ID):
        return None
    return data[0]


def crc8(data: bytes) -> int:
    """CRC-8 SAE J1850 (poly 0x1D, init 0xFF, xorout 0xFF)."""
    crc = 0xFF
    for byte in data:
        crc = _CRC_TABLE[crc ^ byte]
    return crc ^ 0xFF


def frame_crc(frame_id: int, data: bytes) -> int:
    """The CRC byte of a frame: over the id (low, high byte) and every data byte but the last."""
    return crc8(bytes((frame_id & 0xFF, (frame_id >> 8) & 0xFF)) + bytes(data[:-1]))


@dataclass(frozen=True)
class SignalBits:
    """Where one image slot travels in its frame."""

    slot: SignalSlot
    start_bit: int
    bits: int

    @property
    def is_bool(self) -> bool:
        return self.slot.signal.iec_type == "BOOL"


@dataclass(frozen=True)
class FrameMap:
    """One frame: its signals and how often it is due."""

    frame: CanFrame
    index: int  # position among its sender's frames (comm-status bit for bench frames)
    signals: tuple[SignalBits, ...]
    cycle_scans: int

    @property
    def frame_id(self) -> int:
        return self.frame.frame_id

    @property
    def length(self) -> int:
        return self.frame.length

    def payload(self, image: np.ndarray) -> int:
        """The signals' bits (0..51) from an image area."""
        word = 0
        for item in self.signals:
            offset, size = item.slot.offset, item.slot.signal.size_bytes
            if item.is_bool:
                value = 1 if image[offset] else 0
            else:
                value = int.from_bytes(image[offset:offset + size].tobytes(), "little")
            word |= value << item.start_bit
        return word

    def pack(self, image: np.ndarray, counter: int) -> bytes:
        word = self.payload(image) | ((counter % COUNTER_MODULO) << self.frame.counter_bit)
        data = bytearray(word.to_bytes(self.length, "little"))
        data[-1] = frame_crc(self.frame_id, data)
        return bytes(data)

    def counter(self, data: bytes) -> int:
        return (int.from_bytes(bytes(data), "little") >> self.frame.counter_bit) % COUNTER_MODULO

    def unpack(self, data: bytes, image: np.ndarray) -> None:
        """Write the frame's signals into an image area (no checks: see FrameMonitor)."""
        word = int.from_bytes(bytes(data[:self.length]).ljust(self.length, b"\0"), "little")
        for item in self.signals:
            offset, size = item.slot.offset, item.slot.signal.size_bytes
            value = (word >> item.start_bit) & ((1 << item.bits) - 1)
            if item.is_bool:
                image[offset] = value
            else:
                image[offset:offset + size] = np.frombuffer(value.to_bytes(size, "little"), dtype=np.uint8)

    def apply_fault(self, image: np.ndarray) -> None:
        """A stale frame: substitute the signals whose on_fault is "value" (the others hold,
        or go to zero where on_fault is "zero")."""
        for item in self.signals:
            signal = item.slot.signal
            behaviour = signal.fault_behaviour
            if behaviour == "value":
                write_eng(image, item.slot, signal.fault_value)
            elif behaviour == "zero":
                image[item.slot.offset:item.slot.offset + signal.size_bytes] = 0


def write_eng(image: np.ndarray, slot: SignalSlot, value: float) -> None:
    """Write an engineering value as the raw value of its slot (rounded, clamped to the type)."""
    signal = slot.signal
    raw = signal.to_raw(value)
    size = signal.size_bytes
    if signal.iec_type == "REAL":
        data = np.float32(raw).tobytes()
    elif signal.iec_type == "LREAL":
        data = np.float64(raw).tobytes()
    else:
        low, high = TYPE_RANGES[signal.iec_type]
        integer = int(min(max(np.floor(raw + 0.5), low), high))
        data = (1 if integer else 0).to_bytes(1, "little") if signal.iec_type == "BOOL" else \
            integer.to_bytes(size, "little", signed=low < 0)
    image[slot.offset:slot.offset + size] = np.frombuffer(data, dtype=np.uint8)


@dataclass
class FrameMonitor:
    """The receiver's view of one frame: CRC, counter and freshness."""

    frame: FrameMap
    last_counter: int | None = None
    scans_since_accepted: int = 1 << 30  # nothing accepted yet: stale until the first frame
    verdicts: dict[str, int] = field(default_factory=lambda: {ACCEPTED: 0, CORRUPT: 0, REPEATED: 0, OLD: 0})

    def receive(self, data: bytes) -> str:
        """Check one received frame; ACCEPTED means its signals may be used."""
        verdict = self._verdict(bytes(data))
        self.verdicts[verdict] += 1
        return verdict

    def _verdict(self, data: bytes) -> str:
        if len(data) != self.frame.length or data[-1] != frame_crc(self.frame.frame_id, data):
            return CORRUPT
        counter = self.frame.counter(data)
        # after a gap longer than the counter can tell apart, the next good frame resynchronises
        if self.last_counter is not None and self.scans_since_accepted < MAX_COUNTER_DELTA * self.frame.cycle_scans:
            delta = (counter - self.last_counter) % COUNTER_MODULO
            if delta == 0:
                return REPEATED
            if delta > MAX_COUNTER_DELTA:
                return OLD
        self.last_counter = counter
        self.scans_since_accepted = -1  # end_cycle makes it 0
        return ACCEPTED

    def end_cycle(self) -> bool:
        """Close one cycle; True when the frame is stale in it."""
        self.scans_since_accepted += 1
        return self.scans_since_accepted >= self.frame.cycle_scans


@dataclass
class FrameSender:
    """The sender's side of one frame: when it is due, and its counter."""

    frame: FrameMap
    counter: int = 0
    last_payload: int | None = None
    scans_since_sent: int = 0

    def due(self, image: np.ndarray) -> bool:
        """Every cycle for a 1-period frame; else on change or when its cycle is up."""
        self.scans_since_sent += 1
        if self.frame.cycle_scans <= 1 or self.last_payload is None:
            return True
        return self.scans_since_sent >= self.frame.cycle_scans or self.frame.payload(image) != self.last_payload

    def restart(self) -> None:
        """After a restart of its node: due in the next cycle whatever its content, counter running on."""
        self.last_payload = None

    def pack(self, image: np.ndarray) -> bytes:
        self.counter = (self.counter + 1) % COUNTER_MODULO
        self.last_payload = self.frame.payload(image)
        self.scans_since_sent = 0
        return self.frame.pack(image, self.counter)


@dataclass(frozen=True)
class CanMap:
    """Every frame of a layout, by sender, and the comm-status slot."""

    layout: ImageLayout
    bench_frames: tuple[FrameMap, ...]  # inputs of the PLC
    plc_frames: tuple[FrameMap, ...]
    sync_id: int
    comm_status: SignalSlot | None

    @property
    def frames(self) -> tuple[FrameMap, ...]:
        return self.bench_frames + self.plc_frames

    def by_id(self) -> dict[int, FrameMap]:
        return {f.frame_id: f for f in self.frames}

    def write_comm_status(self, image: np.ndarray, stale_bits: int) -> None:
        if self.comm_status is None:
            return
        size = self.comm_status.signal.size_bytes
        image[self.comm_status.offset:self.comm_status.offset + size] = np.frombuffer(
            int(stale_bits).to_bytes(size, "little"), dtype=np.uint8)

    @property
    def image_stale_bit(self) -> int:
        """The comm-status bit that says no fresh inputs arrived at all."""
        if self.comm_status is None:
            return 0
        return 1 << (8 * self.comm_status.signal.size_bytes - IMAGE_STALE_BIT_FROM_TOP)


def build_can_map(layout: ImageLayout, require_complete: bool = True) -> CanMap:
    """The CAN map of a layout; refuses one whose image does not travel whole."""
    definition = layout.definition
    if not definition.frames:
        raise ConfigurationError(f"{definition.path}: defines no [[can_frame]]: the image cannot travel on CAN")
    missing = definition.off_can()
    if require_complete and missing:
        listed = ", ".join(f"{s.name} (line {s.line})" for s in missing)
        raise ConfigurationError(f"{definition.path}: the image does not travel whole on CAN; "
                                 f"give can_frame and can_bit to: {listed}")
    slots = {slot.signal.name: slot for slot in layout.slots}
    period = definition.task_period_ms
    by_sender: dict[str, list[FrameMap]] = {"bench": [], "plc": []}
    for frame in definition.frames:
        members = sorted(definition.frame_signals(frame), key=lambda s: s.can_bit)
        bits = tuple(SignalBits(slots[s.name], s.can_bit, s.can_bits) for s in members)
        group = by_sender[frame.sender]
        group.append(FrameMap(frame, len(group), bits, frame.cycle_ms // period))
    status = definition.with_role("comm-status")
    return CanMap(layout, tuple(by_sender["bench"]), tuple(by_sender["plc"]), definition.can.sync_id,
                  slots[status.name] if status is not None else None)

