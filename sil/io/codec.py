"""Raw image <-> plant signals, compiled: the rig's side of the I/O image.

Each input slot bound to a plant signal is encoded every scan as
raw = raw_at_zero + value / eng_per_raw (rounded and clamped for integer
types, as a terminal does); each output slot that drives a plant input is
decoded to engineering units into it (the trace keeps every output slot's
raw bytes). Unbound input slots (operator and HMI signals) keep what the
rig last wrote into the image. Only the slots in the codec's plans are
touched per scan (Codec.update_rows).
The input with role "heartbeat" is the bench's heartbeat: it counts up by
one every scan (wrapping at its type's range), as the I/O node does.

Faults are injected here, per slot, because this is where a real sensor or
terminal fails: an input can be stuck at a raw value, offset or drifting
in engineering units, or noisy; an output (what reaches the plant) stuck or
offset. See `FAULT_*` and sil/rig/rig.py's `inject_fault`.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic

from sil.io.layout import ImageLayout, SignalSlot

# type codes of the codec tables, with the raw range of the integer types
TYPE_CODES = {
    "BOOL": 0, "SINT": 1, "INT": 2, "DINT": 3, "LINT": 4,
    "USINT": 5, "BYTE": 5, "UINT": 6, "WORD": 6, "UDINT": 7, "DWORD": 7,
    "REAL": 8, "LREAL": 9, "ULINT": 10, "LWORD": 10,
}
_RANGES = {1: (-128, 127), 2: (-32768, 32767), 3: (-2**31, 2**31 - 1), 4: (-2**63, 2**63 - 1),
           5: (0, 255), 6: (0, 65535), 7: (0, 2**32 - 1), 10: (0, 2**64 - 1), 0: (0, 1)}
# table columns: index into y (encode) or u (decode; -1 = none), byte offset, type code,
# eng_per_raw, raw_at_zero, raw_min, raw_max, then the slot's fault: mode, a, b, start time
COLUMNS = 11
C_INDEX, C_OFFSET, C_CODE, C_ENG_PER_RAW, C_RAW_AT_ZERO, C_RAW_MIN, C_RAW_MAX = range(7)
C_FAULT, C_FAULT_A, C_FAULT_B, C_FAULT_T0 = 7, 8, 9, 10
# fault modes (a, b in the slot's engineering units unless said otherwise)
FAULT_NONE = 0
FAULT_STUCK_RAW = 1  # the raw value is a (inputs: what the terminal reports; outputs: raw command)
FAULT_OFFSET = 2  # value + a + b * (t - start): offset a, drift b per second
FAULT_NOISE = 3  # value + a * N(0, 1) each scan
FAULT_MODES = {"none": FAULT_NONE, "stuck_raw": FAULT_STUCK_RAW, "offset": FAULT_OFFSET, "noise": FAULT_NOISE}
HEARTBEAT_INDEX = -2  # C_INDEX of the bench heartbeat (-1: an input no plant signal drives)
# The active rows as a plan (Codec.update_rows): per row its kind, byte offset, plant index and
# table row. The common slots (a healthy INT, DINT, REAL or BOOL terminal, the UINT heartbeat) have
# a kind of their own, so the scan does not dispatch on the type through the generic path (which
# costs about four times as much per slot); any other slot, and every faulty one, takes that path.
PLAN_KIND, PLAN_OFFSET, PLAN_INDEX, PLAN_ROW = range(4)
KIND_GENERIC, KIND_INT, KIND_DINT, KIND_REAL, KIND_BOOL, KIND_HEARTBEAT_UINT = range(6)
_FAST_KINDS = {TYPE_CODES["INT"]: KIND_INT, TYPE_CODES["DINT"]: KIND_DINT, TYPE_CODES["REAL"]: KIND_REAL,
               TYPE_CODES["BOOL"]: KIND_BOOL}


@dataclass
class Codec:
    """The two tables, and the plans of the rows that do something every scan (`update_rows`)."""

    encode_table: np.ndarray  # every input slot; column 0 = plant output index, HEARTBEAT_INDEX or -1
    decode_table: np.ndarray  # every output slot; column 0 = plant input index or -1
    encode_rows: np.ndarray = field(default_factory=lambda: _plan([], np.zeros((0, COLUMNS))))
    decode_rows: np.ndarray = field(default_factory=lambda: _plan([], np.zeros((0, COLUMNS))))

    def update_rows(self) -> None:
        """Recompute the plans (after a fault is injected or cleared): an input slot is encoded
        when a plant signal or the heartbeat drives it or it is stuck; an output slot is
        decoded when it drives a plant input. The others cost nothing per scan (an HMI input
        keeps what the rig wrote; the trace keeps every output's raw bytes)."""
        table = self.encode_table
        encoded = np.flatnonzero((table[:, C_INDEX] >= 0) | (table[:, C_INDEX] == HEARTBEAT_INDEX)
                                 | (table[:, C_FAULT] == FAULT_STUCK_RAW))
        self.encode_rows = _plan(encoded, table)
        self.decode_rows = _plan(np.flatnonzero(self.decode_table[:, C_INDEX] >= 0), self.decode_table)


def _plan(rows, table: np.ndarray) -> np.ndarray:
    plan = np.zeros((len(rows), 4), dtype=np.int64)
    for j, row in enumerate(rows):
        code, index = int(table[row, C_CODE]), int(table[row, C_INDEX])
        kind = KIND_GENERIC
        if table[row, C_FAULT] == FAULT_NONE:
            if index >= 0:
                kind = _FAST_KINDS.get(code, KIND_GENERIC)
            elif index == HEARTBEAT_INDEX and code == TYPE_CODES["UINT"]:
                kind = KIND_HEARTBEAT_UINT
        plan[j] = (kind, int(table[row, C_OFFSET]), index, row)
    return plan


def build_codec(layout: ImageLayout, plant_outputs: tuple[str, ...], plant_inputs: tuple[str, ...]) -> Codec:
    encode = [_row(slot, _plant_index(slot, plant_outputs) if slot.signal.plant else
                   HEARTBEAT_INDEX if slot.signal.role == "heartbeat" else -1) for slot in layout.inputs]
    decode = [_row(slot, _plant_index(slot, plant_inputs) if slot.signal.plant else -1) for slot in layout.outputs]
    codec = Codec(_table(encode), _table(decode))
    codec.update_rows()
    return codec


def _plant_index(slot: SignalSlot, names: tuple[str, ...]) -> int:
    if slot.signal.plant not in names:
        raise KeyError(f"{slot.signal.name} ({slot.signal.direction}) is bound to plant signal "
                       f"{slot.signal.plant!r}, which the plant lacks; it has: {', '.join(names)}")
    return names.index(slot.signal.plant)


def _row(slot: SignalSlot, index: int) -> list[float]:
    code = TYPE_CODES[slot.signal.iec_type]
    low, high = _RANGES.get(code, (-np.inf, np.inf))
    return [index, slot.offset, code, slot.signal.eng_per_raw, slot.signal.raw_at_zero, low, high,
            FAULT_NONE, 0.0, 0.0, 0.0]


def _table(rows: list[list[float]]) -> np.ndarray:
    return np.array(rows, dtype=np.float64).reshape(len(rows), COLUMNS)


# typed loads and stores at a byte offset: a slice's .view() costs about 25 ns per slot, these under 1 ns
_IR = {1: ir.IntType(8), 2: ir.IntType(16), 4: ir.IntType(32), 8: ir.IntType(64)}


def _loader(numba_type, llvm_type):
    @intrinsic
    def load(typingctx, image, offset):
        sig = numba_type(image, types.intp)
        def codegen(context, builder, sig, args):
            array = context.make_array(sig.args[0])(context, builder, args[0])
            pointer = builder.bitcast(builder.gep(array.data, [args[1]]), llvm_type.as_pointer())
            return builder.load(pointer, align=1)
        return sig, codegen
    return load


def _storer(numba_type, llvm_type):
    @intrinsic
    def store(typingctx, image, offset, value):
        sig = types.void(image, types.intp, numba_type)
        def codegen(context, builder, sig, args):
            array = context.make_array(sig.args[0])(context, builder, args[0])
            pointer = builder.bitcast(builder.gep(array.data, [args[1]]), llvm_type.as_pointer())
            value = context.cast(builder, args[2], sig.args[2], numba_type)
            builder.store(value, pointer, align=1)
            return context.get_dummy_value()
        return sig, codegen
    return store


load_i8, load_i16, load_i32, load_i64 = (_loader(t, _IR[n]) for t, n in ((types.int8, 1), (types.int16, 2), (types.int32, 4), (types.int64, 8)))
load_u16, load_u32, load_u64 = (_loader(t, _IR[n]) for t, n in ((types.uint16, 2), (types.uint32, 4), (types.uint64, 8)))
load_f32 = _loader(types.float32, ir.FloatType())
load_f64 = _loader(types.float64, ir.DoubleType())
store_i8, store_i16, store_i32, store_i64 = (_storer(t, _IR[n]) for t, n in ((types.int8, 1), (types.int16, 2), (types.int32, 4), (types.int64, 8)))
store_u16, store_u32, store_u64 = (_storer(t, _IR[n]) for t, n in ((types.uint16, 2), (types.uint32, 4), (types.uint64, 8)))
store_f32 = _storer(types.float32, ir.FloatType())
store_f64 = _storer(types.float64, ir.DoubleType())


@njit(cache=True)
def write_raw(image, offset, code, raw):
    if code == 0:
        image[offset] = 1 if raw != 0.0 else 0
    elif code == 1:
        store_i8(image, offset, np.int8(raw))
    elif code == 2:
        store_i16(image, offset, np.int16(raw))
    elif code == 3:
        store_i32(image, offset, np.int32(raw))
    elif code == 4:
        store_i64(image, offset, np.int64(raw))
    elif code == 5:
        image[offset] = np.uint8(raw)
    elif code == 6:
        store_u16(image, offset, np.uint16(raw))
    elif code == 7:
        store_u32(image, offset, np.uint32(raw))
    elif code == 8:
        store_f32(image, offset, np.float32(raw))
    elif code == 9:
        store_f64(image, offset, raw)
    else:
        store_u64(image, offset, np.uint64(raw))


@njit(cache=True)
def read_raw(image, offset, code):
    if code == 0:
        return 1.0 if image[offset] != 0 else 0.0
    if code == 1:
        return float(load_i8(image, offset))
    if code == 2:
        return float(load_i16(image, offset))
    if code == 3:
        return float(load_i32(image, offset))
    if code == 4:
        return float(load_i64(image, offset))
    if code == 5:
        return float(image[offset])
    if code == 6:
        return float(load_u16(image, offset))
    if code == 7:
        return float(load_u32(image, offset))
    if code == 8:
        return float(load_f32(image, offset))
    if code == 9:
        return load_f64(image, offset)
    return float(load_u64(image, offset))


@njit(cache=True)
def _faulty(table, row, value, t):
    mode = int(table[row, C_FAULT])
    if mode == FAULT_OFFSET:
        return value + table[row, C_FAULT_A] + table[row, C_FAULT_B] * (t - table[row, C_FAULT_T0])
    if mode == FAULT_NOISE:
        return value + table[row, C_FAULT_A] * np.random.standard_normal()
    return value


@njit(cache=True, inline="always")
def _rounded(table, row, value):
    """An integer terminal's count for an engineering value: rounded and saturated."""
    raw = table[row, C_RAW_AT_ZERO] + value / table[row, C_ENG_PER_RAW]
    return min(max(np.floor(raw + 0.5), table[row, C_RAW_MIN]), table[row, C_RAW_MAX])


@njit(cache=True)
def _to_raw(table, row, value):
    code = int(table[row, C_CODE])
    if code != 8 and code != 9:  # integer terminal: round and saturate
        return _rounded(table, row, value)
    return table[row, C_RAW_AT_ZERO] + value / table[row, C_ENG_PER_RAW]


@njit(cache=True)
def encode_inputs(table, plan, y, image, t):
    """Encode the input slots of `plan` (Codec.encode_rows) from the plant outputs y."""
    for j in range(plan.shape[0]):
        kind, offset, row = plan[j, PLAN_KIND], plan[j, PLAN_OFFSET], plan[j, PLAN_ROW]
        if kind == KIND_INT:
            store_i16(image, offset, np.int16(_rounded(table, row, y[plan[j, PLAN_INDEX]])))
        elif kind == KIND_DINT:
            store_i32(image, offset, np.int32(_rounded(table, row, y[plan[j, PLAN_INDEX]])))
        elif kind == KIND_REAL:
            value = table[row, C_RAW_AT_ZERO] + y[plan[j, PLAN_INDEX]] / table[row, C_ENG_PER_RAW]
            store_f32(image, offset, np.float32(value))
        elif kind == KIND_HEARTBEAT_UINT:
            store_u16(image, offset, load_u16(image, offset) + np.uint16(1))  # wraps at 65535 -> 0
        else:
            _encode_generic(table, row, y, image, t)


@njit(cache=True)
def _encode_generic(table, row, y, image, t):
    """One input slot of any type, with its fault."""
    offset, code = int(table[row, C_OFFSET]), int(table[row, C_CODE])
    if int(table[row, C_FAULT]) == FAULT_STUCK_RAW:
        write_raw(image, offset, code, table[row, C_FAULT_A])
    elif table[row, C_INDEX] >= 0:
        value = _faulty(table, row, y[int(table[row, C_INDEX])], t)
        write_raw(image, offset, code, _to_raw(table, row, value))
    elif table[row, C_INDEX] == HEARTBEAT_INDEX:
        beat = read_raw(image, offset, code) + 1.0
        write_raw(image, offset, code, 0.0 if beat > table[row, C_RAW_MAX] else beat)


@njit(cache=True)
def read_inputs(table, image, raw_values):
    """The raw value of every input slot, as the PLC reads it."""
    for row in range(table.shape[0]):
        raw_values[row] = read_raw(image, int(table[row, C_OFFSET]), int(table[row, C_CODE]))


@njit(cache=True)
def decode_outputs(table, plan, image, u, t):
    """Decode the output slots of `plan` (Codec.decode_rows) into the plant inputs u, through
    the terminal's fault if it has one."""
    for j in range(plan.shape[0]):
        kind, offset, row = plan[j, PLAN_KIND], plan[j, PLAN_OFFSET], plan[j, PLAN_ROW]
        if kind == KIND_INT:
            raw = float(load_i16(image, offset))
        elif kind == KIND_BOOL:
            raw = 1.0 if image[offset] != 0 else 0.0
        else:
            _decode_generic(table, row, image, u, t)
            continue
        u[plan[j, PLAN_INDEX]] = (raw - table[row, C_RAW_AT_ZERO]) * table[row, C_ENG_PER_RAW]


@njit(cache=True)
def _decode_generic(table, row, image, u, t):
    """One output slot of any type, with its fault."""
    if int(table[row, C_FAULT]) == FAULT_STUCK_RAW:
        raw = table[row, C_FAULT_A]
    else:
        raw = read_raw(image, int(table[row, C_OFFSET]), int(table[row, C_CODE]))
    value = (raw - table[row, C_RAW_AT_ZERO]) * table[row, C_ENG_PER_RAW]
    u[int(table[row, C_INDEX])] = _faulty(table, row, value, t)


@njit(cache=True)
def seed_codec(seed):
    """Seed the noise of FAULT_NOISE (numba keeps its own generator state)."""
    np.random.seed(seed)
