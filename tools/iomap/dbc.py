"""The CAN mapping as a DBC file (`ttb iomap --format dbc`), written with cantools.

Nodes: BENCH (the I/O node: sensors, operator desk; the plant in the rig)
and PLC. One message per [[can_frame]] with its signals (scale and offset
from the definition's scaling, so a CAN tool shows engineering values),
its rolling counter and CRC, the bench's SYNC message, and the restart's
control frame and boot-up message (after CANopen NMT). A frame decoded
with this file alone gives what the PLC sees.
"""
from __future__ import annotations

from collections import OrderedDict

from cantools.database.can import Database, Message, Node
from cantools.database.can import Signal as DbcSignal
from cantools.database.can.formats.dbc import DbcAttribute, DbcAttributeDefinition, DbcSpecifics
from cantools.database.conversion import BaseConversion

from sil.io.canmap import BOOT_UP_DATA, BOOT_UP_ID, CONTROL_BYTES, CONTROL_ID, CONTROL_WARM_RESTART, SYNC_BYTES
from sil.io.definition import CAN_COUNTER_BITS, CAN_CRC_BITS, Signal
from sil.io.layout import ImageLayout
from tools.iomap.table import eng_range

NODES = {"bench": "BENCH", "plc": "PLC"}
SIGNED = {"SINT", "INT", "DINT", "LINT"}
SYNC_NAME = "BenchSync"
SYNC_SIGNAL = "SyncCycle"
CONTROL_NAME = "BenchPlcControl"
BOOT_UP_NAME = "PlcBootUp"
CRC_COMMENT = ("CRC-8 SAE J1850 (poly 0x1D, init 0xFF, xorout 0xFF) over the frame id (low byte, high byte) "
               "and every data byte but this last one")
COUNTER_COMMENT = "rolling counter: +1 per transmission, mod 16"


def _signal(item: Signal, receiver: str) -> DbcSignal:
    is_float = item.iec_type in ("REAL", "LREAL")
    scale = item.eng_per_raw
    offset = -item.raw_at_zero * item.eng_per_raw
    found = eng_range(item)
    return DbcSignal(
        name=item.name,
        start=item.can_bit,
        length=item.can_bits,
        byte_order="little_endian",
        is_signed=item.iec_type in SIGNED,
        conversion=BaseConversion.factory(scale=scale, offset=offset, is_float=is_float),
        minimum=found[0] if found else None,
        maximum=found[1] if found else None,
        unit=item.eng_unit or None,
        comment=item.description,
        receivers=[receiver],
    )


def _plain(name: str, start: int, length: int, comment: str, receiver: str) -> DbcSignal:
    return DbcSignal(name=name, start=start, length=length, byte_order="little_endian", comment=comment,
                     receivers=[receiver])


def build_database(layout: ImageLayout) -> Database:
    definition = layout.definition
    messages = [Message(
        frame_id=definition.can.sync_id, name=SYNC_NAME, length=SYNC_BYTES,
        signals=[_plain(SYNC_SIGNAL, 0, 8 * SYNC_BYTES, "cycle number of the bench (scan index)", NODES["plc"])],
        senders=[NODES["bench"]], cycle_time=definition.task_period_ms,
        comment="The bench's cycle trigger: sent after its frames; the PLC scans on it")]
    messages.append(Message(
        frame_id=CONTROL_ID, name=CONTROL_NAME, length=CONTROL_BYTES,
        signals=[_plain("ControlCommand", 0, 8, f"{CONTROL_WARM_RESTART:#x}: warm restart (RETAIN kept)", NODES["plc"]),
                 _plain("ControlNode", 8, 8, "node id of the PLC, 0: every node", NODES["plc"])],
        senders=[NODES["bench"]],
        comment="The bench restarts the PLC between two cycles (CANopen NMT reset node)"))
    messages.append(Message(
        frame_id=BOOT_UP_ID, name=BOOT_UP_NAME, length=len(BOOT_UP_DATA),
        signals=[_plain("BootUpState", 0, 8, "0: booted", NODES["bench"])], senders=[NODES["plc"]],
        comment="The PLC node's answer once restarted (CANopen boot-up); all its frames follow in the next cycle"))
    for frame in definition.frames:
        receiver = NODES["plc" if frame.sender == "bench" else "bench"]
        members = sorted(definition.frame_signals(frame), key=lambda s: s.can_bit)
        signals = [_signal(s, receiver) for s in members]
        signals.append(_plain(f"{frame.name}_Counter", frame.counter_bit, CAN_COUNTER_BITS, COUNTER_COMMENT, receiver))
        signals.append(_plain(f"{frame.name}_CRC", frame.crc_bit, CAN_CRC_BITS, CRC_COMMENT, receiver))
        messages.append(Message(frame_id=frame.frame_id, name=frame.name, length=frame.length, signals=signals,
                                senders=[NODES[frame.sender]], cycle_time=frame.cycle_ms,
                                comment=frame.description or None, is_fd=frame.is_fd))
    nodes = [Node(NODES["bench"], comment="The bench's I/O node: sensors and operator desk (the plant in the rig)"),
             Node(NODES["plc"], comment="The belt-control PLC")]
    database = Database(messages=messages, nodes=nodes, version=f"layout {layout.layout_hash:#018x}")
    if definition.can.fd:  # a CAN FD bus: DBC tools read the frame format from BusType and VFrameFormat
        bus_type = DbcAttributeDefinition(name="BusType", default_value="CAN", kind=None, type_name="STRING")
        database.dbc = DbcSpecifics(attributes=OrderedDict(BusType=DbcAttribute(value="CAN FD", definition=bus_type)),
                                    attribute_definitions=OrderedDict(BusType=bus_type))
    return database


def dbc_text(layout: ImageLayout) -> str:
    if not layout.definition.frames:
        raise ValueError(f"{layout.definition.path} defines no [[can_frame]]: there is no CAN mapping to write")
    # cantools writes CRLF; LF keeps the file's bytes the same on every platform and in git
    return build_database(layout).as_dbc_string().replace("\r\n", "\n")
