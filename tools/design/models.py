"""The brief's transfer functions (section 4) and the machine data the design needs.

Every model is kept in factored form (a gain and low-order factors), so it can
become a well-conditioned state-space model by putting small blocks in
series: the centring plant spans poles from 0 to 550 rad/s, and a single
companion-form realization of its product polynomial would lose digits in the
discretisation at 1 ms.

Units: frequencies in rad/s, the actuator command U in % of full scale,
positions in mm, roller speed n in rpm (brief 3.5: the drift law is per rpm).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import reduce

import control as ct
import numpy as np

__all__ = [
    "Factor",
    "FactoredTF",
    "BeltGeometry",
    "BELT",
    "DRIFT_GAIN_MM_S_PER_MM_RPM",
    "MISALIGNMENT_FACTOR",
    "actuator_plant",
    "position_controller",
    "positioned_actuator",
    "centring_plant_per_rpm",
    "centring_controller_at_1rpm",
    "brief_centring_controller_at_1rpm",
    "centring_reference_filter",
]

Polynomial = tuple[float, ...]


@dataclass(frozen=True)
class Factor:
    """One low-order factor num(s)/den(s), coefficients in descending powers of s."""

    num: Polynomial
    den: Polynomial

    def tf(self) -> ct.TransferFunction:
        return ct.tf(list(self.num), list(self.den))

    def ss(self) -> ct.StateSpace:
        return ct.ss(self.tf())


@dataclass(frozen=True)
class FactoredTF:
    """A transfer function gain * prod(factors), with its zeros and poles at hand.

    `zeros_rad_s` and `poles_rad_s` are the roots of the factors' numerators
    and denominators (s-plane, rad/s).
    """

    name: str
    gain: float
    factors: tuple[Factor, ...]

    def tf(self) -> ct.TransferFunction:
        """The product as one python-control transfer function (continuous)."""
        return reduce(lambda a, b: a * b, (f.tf() for f in self.factors), ct.tf([self.gain], [1.0]))

    def ss(self) -> ct.StateSpace:
        """The product as a series connection of the factors' small realizations."""
        blocks = [f.ss() for f in self.factors]
        system = reduce(lambda a, b: ct.series(a, b), blocks)
        return ct.ss(system.A, system.B, self.gain * system.C, self.gain * system.D)

    def scaled(self, factor: float, name: str) -> FactoredTF:
        return FactoredTF(name, self.gain * factor, self.factors)

    def times(self, other: FactoredTF, name: str) -> FactoredTF:
        return FactoredTF(name, self.gain * other.gain, self.factors + other.factors)

    @property
    def zeros_rad_s(self) -> np.ndarray:
        return _roots(f.num for f in self.factors)

    @property
    def poles_rad_s(self) -> np.ndarray:
        return _roots(f.den for f in self.factors)

    def describe(self) -> str:
        """The factored form as text, e.g. "5120 (s + 0.67) / (s (s + 160))"."""
        num = [_poly_text(f.num) for f in self.factors if len(f.num) > 1]
        den = [_poly_text(f.den) for f in self.factors if len(f.den) > 1]
        numerator = " ".join([f"{self.gain:g}"] + [t if t == "s" else f"({t})" for t in num])
        terms = [t if t == "s" else f"({t})" for t in den]
        if not terms:
            return numerator
        denominator = terms[0] if len(terms) == 1 else f"({' '.join(terms)})"
        return f"{numerator} / {denominator}"

    def __call__(self, s: np.ndarray | complex) -> np.ndarray:
        """Evaluate at complex frequencies s (rad/s), factor by factor."""
        s = np.asarray(s, dtype=complex)
        value = np.full(s.shape, self.gain, dtype=complex)
        for f in self.factors:
            value = value * np.polyval(f.num, s) / np.polyval(f.den, s)
        return value


def _roots(polys) -> np.ndarray:
    roots = [np.roots(p) for p in polys if len(p) > 1]
    return np.sort_complex(np.concatenate(roots)) if roots else np.zeros(0)


def _poly_text(poly: Polynomial) -> str:
    """(1, 0.67) -> "s + 0.67"; (1, 41.8, 484) -> "s^2 + 41.8 s + 484"; (1, 0) -> "s"."""
    order = len(poly) - 1
    terms = []
    for i, c in enumerate(poly):
        power = order - i
        if c == 0.0:
            continue
        base = "s" if power == 1 else (f"s^{power}" if power > 1 else "")
        coefficient = "" if (c == 1.0 and base) else f"{abs(c):g}"
        text = " ".join(t for t in (coefficient, base) if t)
        terms.append(("- " if c < 0 else "+ ") + text)
    joined = " ".join(terms)
    return joined[2:] if joined.startswith("+ ") else "-" + joined[2:]


def _lead(z: float) -> Polynomial:
    """(s + z)."""
    return (1.0, z)


@dataclass(frozen=True)
class BeltGeometry:
    """Belt and roller data for the ripple and the gain schedule (brief 1, 3.4, 3.5)."""

    roller_diameter_m: float = 1.0
    belt_length_m: float = 5.6
    max_speed_km_h: float = 150.0
    ripple_amplitude_mm: float = 0.5  # upper end of the brief's 0.4..0.5 mm

    def roller_speed_rpm(self, belt_speed_km_h: np.ndarray | float) -> np.ndarray:
        """Roller speed n [rpm] for a belt speed [km/h]: v = pi D n / 60."""
        v_m_s = np.asarray(belt_speed_km_h, dtype=float) / 3.6
        return v_m_s * 60.0 / (math.pi * self.roller_diameter_m)

    def ripple_frequency_hz(self, belt_speed_km_h: np.ndarray | float) -> np.ndarray:
        """Micrometer ripple frequency [Hz]: once per belt revolution, v / L_b."""
        return np.asarray(belt_speed_km_h, dtype=float) / 3.6 / self.belt_length_m


BELT = BeltGeometry()

# Drift law eta_dot = 0.0146 n dxi (brief 3.5), n in rpm: [mm/s per mm per rpm].
DRIFT_GAIN_MM_S_PER_MM_RPM = 0.0146
# The application's control logic moves both actuators by half of dxi_ref in opposite
# directions (FB_ControlLogic), so the roller's misalignment changes by dxi_ref itself.
# (The brief's logic of 4.1 moved one actuator by half of it: a factor 0.5.)
MISALIGNMENT_FACTOR = 1.0


def actuator_plant() -> FactoredTF:
    """G_HA(s) = 3.635e5 / (s (s + 500)^2): valve command U [%] -> position [mm]."""
    return FactoredTF(
        "G_HA", 3.635e5, (Factor((1.0,), (1.0, 0.0)), Factor((1.0,), _lead(500.0)), Factor((1.0,), _lead(500.0)))
    )


def position_controller() -> FactoredTF:
    """Gc_xi(s) = 5120 (s + 0.67) / (s (s + 160)): error [mm] -> command [%]."""
    return FactoredTF("Gc_xi", 5120.0, (Factor(_lead(0.67), (1.0, 0.0)), Factor((1.0,), _lead(160.0))))


def positioned_actuator() -> FactoredTF:
    """G_a_ctrl(s) = 5.5636e6 (s+50)(s+10) / ((s+550)^2 (s+19)(s^2+41.8 s+484)).

    Position reference [mm] -> position [mm] of one position-controlled actuator.
    """
    return FactoredTF(
        "G_a_ctrl",
        5.5636e6,
        (
            Factor(_lead(50.0), _lead(550.0)),
            Factor(_lead(10.0), _lead(550.0)),
            Factor((1.0,), _lead(19.0)),
            Factor((1.0,), (1.0, 41.8, 484.0)),
        ),
    )


def centring_plant_per_rpm() -> FactoredTF:
    """Gp(s) / n = G_a_ctrl(s) 0.0146 / s: dxi_ref [mm] -> eta [mm], per rpm of n.

    The brief's Gp carries the factor n; the controller divides by n (gain
    schedule), so the loop is designed and analysed with Gp/n.
    """
    drift = FactoredTF("G_eta_dxi/n", DRIFT_GAIN_MM_S_PER_MM_RPM, (Factor((1.0,), (1.0, 0.0)),))
    return positioned_actuator().times(drift, "Gp/n").scaled(MISALIGNMENT_FACTOR, "Gp/n")


# The application's centring controller (docs/design.md, "Centring"): a PI with two
# roll-off poles, crossover about 1.5 rad/s, and a reference filter that cancels the
# PI's zero, so the reference step does not overshoot while a misalignment error (a
# step of drift rate at the plant's input) is integrated out within seconds; the
# brief's controller below takes minutes for it (its zero at 0.02 rad/s).
CENTRING_GAIN_RPM = 100.0  # high-frequency gain of the PI part [rpm]: crossover ~1.5 rad/s
CENTRING_ZERO_RAD_S = 0.5  # PI zero: a third of the crossover (phase margin ~57 deg)
CENTRING_ROLL_OFF_RAD_S = (10.0, 20.0)  # roll-off poles: quantisation noise and ripple harmonics


def centring_controller_at_1rpm() -> FactoredTF:
    """Gc_eta(s) n = 100 * 200 (s + 0.5) / (s (s + 10) (s + 20)).

    Maps the scheduled error e/n [mm/rpm] to dxi_ref [mm]; its gain is in rpm.
    """
    p1, p2 = CENTRING_ROLL_OFF_RAD_S
    return FactoredTF(
        "Gc_eta*n",
        CENTRING_GAIN_RPM * p1 * p2,
        (Factor(_lead(CENTRING_ZERO_RAD_S), (1.0, 0.0)), Factor((1.0,), _lead(p1)), Factor((1.0,), _lead(p2))),
    )


def centring_reference_filter() -> FactoredTF:
    """F(s) = 0.5 / (s + 0.5): the belt reference through a first-order lag at the PI's zero."""
    return FactoredTF("F_eta", CENTRING_ZERO_RAD_S, (Factor((1.0,), _lead(CENTRING_ZERO_RAD_S)),))


def brief_centring_controller_at_1rpm() -> FactoredTF:
    """The brief's Gc_eta(s) n = 358.4 (s+0.2)(s+0.02) / (s (s+3.2)(s+0.32)), kept for comparison.

    Designed for the brief's logic (factor 0.5); its integral action is slow
    (zero at 0.02 rad/s): an unlearned misalignment takes minutes to integrate out.
    """
    return FactoredTF(
        "Gc_eta*n (brief)",
        358.4,
        (Factor(_lead(0.2), (1.0, 0.0)), Factor(_lead(0.02), _lead(3.2)), Factor((1.0,), _lead(0.32))),
    )
