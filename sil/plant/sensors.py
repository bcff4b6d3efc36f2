"""What the transducers see, in engineering units (brief 1, 3.5).

The rig encodes these readings into terminal counts from the I/O
definition; `SensorRanges` states the ranges and formats we chose so that
the definition can be written from it (docs/plant.md lists them).

- Piston position (magnetostrictive): true position + white noise, rounded
  to 0.01 mm.
- Chamber pressure (4-20 mA, EL3152): gauge pressure + offset + linear
  drift + white noise.
- Belt lateral position (laser CCD micrometer, +-10 V, EL3102): true eta +
  the belt's width ripple (fundamental once per belt revolution plus a
  second harmonic) + white noise, rounded to 0.2 mm and clipped to the
  field of view.
- Roller speed (torque meter's speed output, +-10 V, EL3102): true speed +
  white noise.

Noise is white, drawn once per scan (in `step`) from a SplitMix64 stream
keyed by numba's generator of the calling thread, and shaped through an
inverse-CDF table (Gaussian in 4096 levels, truncated at about +-3.7
sigma); call `seed_plant(seed)` before a run (from a fresh state) for a
reproducible sequence.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from sil.plant.params import (P_MIC_INV_RES, P_MIC_MAX_MM, P_MIC_MIN_MM, P_MIC_NOISE_MM, P_MIC_RES_MM,
                              P_P_DRIFT_BAR_S, P_P_NOISE_BAR, P_P_OFFSET_BAR, P_POS_INV_RES, P_POS_NOISE_MM,
                              P_POS_RES_MM, P_RTAB_INV_STEP, P_SPEED_NOISE_RPM, NOISE_BITS, NTAB_START,
                              RIPPLE_TABLE_POINTS, RTAB_START)

# noise slots, in this order, from the state's noise block
NOISE_POS_EXT, NOISE_POS_INT = 0, 1
NOISE_P_UP_EXT, NOISE_P_DW_EXT, NOISE_P_UP_INT, NOISE_P_DW_INT = 2, 3, 4, 5
NOISE_MICROMETER, NOISE_SPEED = 6, 7
NOISE_SLOTS = 8  # samples per scan
NOISE_KEY = NOISE_SLOTS  # the stream's key: an integer below 2^53, drawn from numba's generator
NOISE_SCAN = NOISE_KEY + 1  # scans drawn since the key (0: draw a new key first)
NOISE_BLOCK = NOISE_SCAN + 1  # state slots of the noise
SCANS_PER_KEY = 256  # a key serves this many scans (2 * 256 SplitMix64 outputs)
_TWO_53 = float(2 ** 53)
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_FIELD_BITS = np.uint64(NOISE_BITS)
_FIELD_MASK = np.uint64(2 ** NOISE_BITS - 1)
_FIELDS_PER_WORD = 64 // NOISE_BITS
_WORDS_PER_SCAN = -(-NOISE_SLOTS // _FIELDS_PER_WORD)


@njit(cache=True)
def seed_plant(seed):
    """Seed the plant's noise (numba's generator of the calling thread)."""
    np.random.seed(seed)


@njit(cache=True, inline="always")
def _splitmix64(z):
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


@njit(cache=True, inline="always")
def draw_noise(p, x, start):
    """Fresh unit-variance samples for this scan into x[start:start + NOISE_SLOTS].

    The bits come from a SplitMix64 stream (outputs mix(key + j golden), j = 1, 2, ...)
    whose key numba's generator (seeded by `seed_plant`) draws every SCANS_PER_KEY
    scans: a call into that generator would cost more than all the rest. 12 bits per
    sample pick one of 4096 equal-probability values of the inverse normal CDF."""
    scan = x[start + NOISE_SCAN]
    if scan == 0.0:
        x[start + NOISE_KEY] = math.floor(np.random.random() * _TWO_53)
    counter = np.uint64(x[start + NOISE_KEY]) + np.uint64(scan) * np.uint64(_WORDS_PER_SCAN) * _GOLDEN
    x[start + NOISE_SCAN] = scan + 1.0 if scan + 1.0 < SCANS_PER_KEY else 0.0
    bits = np.uint64(0)
    left = 0
    for k in range(NOISE_SLOTS):
        if left == 0:
            counter += _GOLDEN
            bits = _splitmix64(counter)
            left = _FIELDS_PER_WORD
        x[start + k] = p[NTAB_START + int(bits & _FIELD_MASK)]
        bits >>= _FIELD_BITS
        left -= 1


@njit(cache=True, inline="always")
def quantize(value, resolution, inverse):
    """Round to the sensor's resolution, given with its inverse (none when the resolution is 0)."""
    if resolution <= 0.0:
        return value
    return resolution * math.floor(value * inverse + 0.5)


@njit(cache=True, inline="always")
def ripple_mm(p, belt_travel_m):
    """The micrometer's ripple [mm] at a belt travel (repeats once per belt revolution)."""
    f = belt_travel_m * p[P_RTAB_INV_STEP]
    start = RTAB_START
    last = RIPPLE_TABLE_POINTS - 1.0
    if f <= 0.0:
        return p[start]
    if f >= last:
        return p[start + int(last)]
    i = int(f)
    return p[start + i] + (f - i) * (p[start + i + 1] - p[start + i])


@njit(cache=True, inline="always")
def measured_position_mm(p, true_mm, noise):
    return quantize(true_mm + p[P_POS_NOISE_MM] * noise, p[P_POS_RES_MM], p[P_POS_INV_RES])


@njit(cache=True, inline="always")
def pressure_bias_bar(p, t_s):
    """What every pressure channel adds at time t_s: its offset and its drift so far [bar]."""
    return p[P_P_OFFSET_BAR] + p[P_P_DRIFT_BAR_S] * t_s


@njit(cache=True, inline="always")
def measured_pressure_bar(p, gauge_bar, noise, bias_bar):
    return gauge_bar + bias_bar + p[P_P_NOISE_BAR] * noise


@njit(cache=True, inline="always")
def measured_lateral_mm(p, eta_mm, ripple, noise):
    reading = quantize(eta_mm + ripple + p[P_MIC_NOISE_MM] * noise, p[P_MIC_RES_MM], p[P_MIC_INV_RES])
    return min(max(reading, p[P_MIC_MIN_MM]), p[P_MIC_MAX_MM])


@njit(cache=True, inline="always")
def measured_speed_rpm(p, rpm, noise):
    return rpm + p[P_SPEED_NOISE_RPM] * noise


# --------------------------------------------------------------------------- ranges for the rig
@dataclass(frozen=True)
class AnalogChannel:
    """One transducer channel: engineering range <-> electrical signal <-> terminal counts (linear)."""

    plant_output: str  # the plant output the channel reads (or the plant input it drives)
    terminal: str
    eng_min: float
    eng_max: float
    eng_unit: str
    signal_min: float
    signal_max: float
    signal_unit: str
    raw_min: int
    raw_max: int

    @property
    def eng_per_raw(self) -> float:
        """Engineering units per count (the I/O definition's eng_per_raw)."""
        return (self.eng_max - self.eng_min) / (self.raw_max - self.raw_min)

    @property
    def raw_at_zero(self) -> float:
        """Counts at engineering zero (the I/O definition's raw_at_zero)."""
        return self.raw_min - self.eng_min / self.eng_per_raw

    def to_raw(self, value: float) -> int:
        raw = math.floor(self.raw_at_zero + value / self.eng_per_raw + 0.5)
        return int(min(max(raw, self.raw_min), self.raw_max))

    def to_signal(self, value: float) -> float:
        """The electrical signal (V or mA) for an engineering value, unclipped."""
        span = (self.signal_max - self.signal_min) / (self.eng_max - self.eng_min)
        return self.signal_min + (value - self.eng_min) * span


def _channel(*args) -> AnalogChannel:
    return AnalogChannel(*args)


@dataclass(frozen=True)
class SensorRanges:
    """The ranges and raw formats of the bench's I/O as this plant assumes them.

    Position: the transducer reports counts of 0.01 mm directly (DINT).
    Pressure: 0..250 bar gauge as 4..20 mA, EL3152 counts 0..32767; a
      current below `wire_break_ma` (a broken wire reads 0 mA) sets the
      terminal's error bit.
    Micrometer: 0..26 mm as -10..+10 V, EL3102 counts -32767..32767 (the
      centred belt, 13 mm, reads 0 V).
    Roller speed: -1000..+1000 rpm as -10..+10 V, EL3102 (150 km/h =
      795.8 rpm; the reverse gear gives negative speeds).
    Valve command: -100..+100 % as -10..+10 V, EL4132 counts -32767..32767.
    """

    position: AnalogChannel = field(default_factory=lambda: _channel(
        "pos_ext_measured_mm", "magnetostrictive transducer (SSI-like counts)", 0.0, 1000.0, "mm",
        0.0, 1000.0, "mm", 0, 100000))
    pressure: AnalogChannel = field(default_factory=lambda: _channel(
        "p_up_ext_measured_bar", "EL3152 (4..20 mA)", 0.0, 250.0, "bar", 4.0, 20.0, "mA", 0, 32767))
    micrometer: AnalogChannel = field(default_factory=lambda: _channel(
        "belt_lateral_measured_mm", "EL3102 (+-10 V)", 0.0, 26.0, "mm", -10.0, 10.0, "V", -32767, 32767))
    roller_speed: AnalogChannel = field(default_factory=lambda: _channel(
        "roller_speed_measured_rpm", "EL3102 (+-10 V)", -1000.0, 1000.0, "rpm", -10.0, 10.0, "V", -32767, 32767))
    valve_command: AnalogChannel = field(default_factory=lambda: _channel(
        "valve_ext_pct", "EL4132 (+-10 V)", -100.0, 100.0, "%", -10.0, 10.0, "V", -32767, 32767))
    wire_break_ma: float = 3.6  # below this loop current the EL3152 channel reports an error
