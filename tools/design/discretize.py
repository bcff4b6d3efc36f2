"""Discrete realizations of the controllers, in the form the ST runs them.

Both controllers are strictly proper with one pole at s = 0 and other simple
real poles, so they split into partial fractions

    Gc(s) = A/s + sum_i B_i / (s + p_i)

and each part is discretised by Tustin (s = (2/T) (z - 1)/(z + 1)). With the
error sum E[k] = e[k] + e[k-1] every part is one well-conditioned recursion:

    integrator:  I[k] = I[k-1] + (A T/2) E[k]
    section i:   S_i[k] = a_i S_i[k-1] + g_i E[k],
                 a_i = (1 - p_i T/2) / (1 + p_i T/2),  g_i = (B_i T/2) / (1 + p_i T/2)
    output:      u[k] = I[k] + sum_i S_i[k]

Tustin is linear in the transfer function, so the sum of the parts is the
Tustin image of the whole controller. Coefficients are rounded to the ST
type's precision (REAL = float32, LREAL = float64) before anything is
analysed, so the analysis and the reference implementation see the values
the PLC holds.
"""
from __future__ import annotations

from dataclasses import dataclass

import control as ct
import numpy as np

from tools.design.models import FactoredTF, centring_controller_at_1rpm, centring_reference_filter, position_controller
from tools.design.requirements import TASK_PERIOD_S

__all__ = [
    "PartialFractions",
    "partial_fractions",
    "StField",
    "ControllerDesign",
    "position_design",
    "centring_design",
    "round_to_precision",
]

ST_PRECISION_DTYPES = {"REAL": np.float32, "LREAL": np.float64}


@dataclass(frozen=True)
class PartialFractions:
    """Gc(s) = integrator_residue / s + sum(residue_i / (s + pole_i)).

    Residues in the controller's output unit per input unit per second,
    poles p_i > 0 in rad/s (the section's pole sits at s = -p_i).
    """

    integrator_residue: float
    section_residues: tuple[float, ...]
    section_poles_rad_s: tuple[float, ...]

    def __call__(self, s: np.ndarray | complex) -> np.ndarray:
        s = np.asarray(s, dtype=complex)
        value = self.integrator_residue / s
        for b, p in zip(self.section_residues, self.section_poles_rad_s):
            value = value + b / (s + p)
        return value


def partial_fractions(controller: FactoredTF) -> PartialFractions:
    """Split a strictly proper controller with simple real poles, one at 0.

    Residue at pole q: K prod(q - z_j) / prod_{k != q}(q - p_k), evaluated from
    the factored form (exact to rounding, unlike a polynomial residue fit).
    """
    zeros = controller.zeros_rad_s
    poles = controller.poles_rad_s
    if len(zeros) >= len(poles):
        raise ValueError(f"{controller.name} is not strictly proper")
    if np.any(np.abs(poles.imag) > 0.0):
        raise ValueError(f"{controller.name} has complex poles; this realization needs real ones")
    real_poles = np.sort(poles.real)[::-1]  # 0 first, then the faster poles
    if abs(real_poles[0]) > 0.0 or np.any(real_poles[1:] >= 0.0) or len(set(real_poles)) != len(real_poles):
        raise ValueError(f"{controller.name} needs one pole at 0 and distinct stable real poles")

    def residue(q: float) -> float:
        others = [p for p in real_poles if p != q]
        return float(controller.gain * np.prod([q - z for z in zeros]).real / np.prod([q - p for p in others]))

    sections = real_poles[1:][::-1]  # fastest pole first
    return PartialFractions(
        integrator_residue=residue(0.0),
        section_residues=tuple(residue(float(p)) for p in sections),
        section_poles_rad_s=tuple(float(-p) for p in sections),
    )


def round_to_precision(value: float, precision: str) -> float:
    """The value as the ST type holds it (REAL: nearest float32), as a Python float."""
    return float(ST_PRECISION_DTYPES[precision](value))


@dataclass(frozen=True)
class StField:
    """One field of the generated ST STRUCT: name, value (already rounded), unit, meaning."""

    name: str
    value: float
    unit: str
    meaning: str


@dataclass(frozen=True)
class ControllerDesign:
    """A controller's continuous model, its realization and the ST STRUCT carrying it.

    integrator_gain, poles[i], gains[i] are the recursion coefficients of the
    module docstring, rounded to `precision`; poles[i]/gains[i] belong to the
    section with continuous pole fractions.section_poles_rad_s[i].
    """

    key: str
    st_type: str
    precision: str
    sample_period_s: float
    continuous: FactoredTF
    fractions: PartialFractions
    integrator_gain: float
    poles: tuple[float, ...]
    gains: tuple[float, ...]
    fields: tuple[StField, ...]
    input_unit: str
    output_unit: str
    # optional first-order filter F(s) = c / (s + c) of the reference ahead of the error,
    # by Tustin: R_f[k] = reference_pole R_f[k-1] + reference_gain (r[k] + r[k-1])
    reference_filter: FactoredTF | None = None
    reference_pole: float = 0.0
    reference_gain: float = 0.0

    def reference_filter_state_space(self) -> ct.StateSpace | None:
        """The reference filter's recursion as a discrete model r -> R_f (states R_f[k-1], r[k-1])."""
        if self.reference_filter is None:
            return None
        a, g = self.reference_pole, self.reference_gain
        return ct.ss([[a, g], [0.0, 0.0]], [[g], [1.0]], [[a, g]], [[g]], self.sample_period_s)

    def state_space(self) -> ct.StateSpace:
        """The recursion as a discrete state-space model e -> u (dt = sample period).

        States: I[k-1], S_1[k-1] .. S_m[k-1], e[k-1]. Built from the rounded
        coefficients, block-diagonal in the sections (no conditioning loss).
        """
        m = len(self.poles)
        n = m + 2
        a = np.zeros((n, n))
        b = np.zeros((n, 1))
        c = np.zeros((1, n))
        gains = (self.integrator_gain,) + self.gains
        poles = (1.0,) + self.poles
        for i, (pole, gain) in enumerate(zip(poles, gains)):
            a[i, i] = pole
            a[i, n - 1] = gain  # the e[k-1] half of E[k]
            b[i, 0] = gain
            c[0, i] = pole
            c[0, n - 1] += gain
        b[n - 1, 0] = 1.0
        d = np.array([[sum(gains)]])
        return ct.ss(a, b, c, d, self.sample_period_s)

    def frequency_response(self, omega_rad_s: np.ndarray) -> np.ndarray:
        """Exact response of the recursion at z = exp(j omega T)."""
        z = np.exp(1j * np.asarray(omega_rad_s, dtype=float) * self.sample_period_s)
        tustin_sum = (1.0 + 1.0 / z)
        value = self.integrator_gain * tustin_sum / (1.0 - 1.0 / z)
        for pole, gain in zip(self.poles, self.gains):
            value = value + gain * tustin_sum / (1.0 - pole / z)
        return value

    def field_value(self, name: str) -> float:
        for field in self.fields:
            if field.name == name:
                return field.value
        raise KeyError(name)


def _tustin(
    fractions: PartialFractions, period_s: float, precision: str
) -> tuple[float, tuple[float, ...], tuple[float, ...]]:
    """(integrator gain, section poles, section gains) of the Tustin recursions, rounded."""
    half = period_s / 2.0
    integrator_gain = round_to_precision(fractions.integrator_residue * half, precision)
    poles = tuple(
        round_to_precision((1.0 - p * half) / (1.0 + p * half), precision) for p in fractions.section_poles_rad_s
    )
    gains = tuple(
        round_to_precision(b * half / (1.0 + p * half), precision)
        for b, p in zip(fractions.section_residues, fractions.section_poles_rad_s)
    )
    return integrator_gain, poles, gains


def position_design(period_s: float = TASK_PERIOD_S) -> ControllerDesign:
    """Gc_xi = A/s + B/(s + p) by Tustin, REAL coefficients for ST_PositionControllerDesign."""
    controller = position_controller()
    fractions = partial_fractions(controller)
    if len(fractions.section_poles_rad_s) != 1:
        raise ValueError("the position FB has one first-order section")
    precision = "REAL"
    ig, (pole,), (gain,) = _tustin(fractions, period_s, precision)
    a, (b,), (p,) = fractions.integrator_residue, fractions.section_residues, fractions.section_poles_rad_s
    fields = (
        StField("SamplePeriod_s", round_to_precision(period_s, precision), "s", "task period the coefficients are for"),
        StField("IntegratorGain", ig, "%/mm", f"A*T/2, A = {a:.6g} %/(mm s), on E = e[k] + e[k-1]"),
        StField("LagPole", pole, "-", f"(1 - p*T/2) / (1 + p*T/2), p = {p:.6g} rad/s"),
        StField("LagGain", gain, "%/mm", f"(B*T/2) / (1 + p*T/2), B = {b:.6g} %/(mm s), on E"),
    )
    return ControllerDesign(
        key="position",
        st_type="ST_PositionControllerDesign",
        precision=precision,
        sample_period_s=period_s,
        continuous=controller,
        fractions=fractions,
        integrator_gain=ig,
        poles=(pole,),
        gains=(gain,),
        fields=fields,
        input_unit="mm",
        output_unit="%",
    )


def centring_design(period_s: float = TASK_PERIOD_S) -> ControllerDesign:
    """Gc_eta n = A/s + B1/(s + p1) + B2/(s + p2) by Tustin, LREAL coefficients.

    Input is the scheduled error e/n [mm/rpm], output dxi_ref [mm]; the gains
    are therefore in rpm (mm of dxi_ref per mm/rpm). LREAL because the poles
    sit within 3.2e-3 of 1 and the increments per scan are tiny against the
    states: a 0.01 mm error at 800 rpm adds about 2e-8 mm per scan to the
    integrator, below the resolution of a float32 state near 1 mm (6e-8 mm),
    so a REAL integrator would stop integrating small errors.
    """
    controller = centring_controller_at_1rpm()
    fractions = partial_fractions(controller)
    if len(fractions.section_poles_rad_s) != 2:
        raise ValueError("the centring FB has two first-order sections")
    precision = "LREAL"
    ig, poles, gains = _tustin(fractions, period_s, precision)
    a = fractions.integrator_residue
    fields = [
        StField("SamplePeriod_s", period_s, "s", "task period the coefficients are for"),
        StField("IntegratorGain", ig, "rpm", f"A*T/2, A = {a:.6g} rpm/s, on ErrorSum = En[k] + En[k-1]"),
    ]
    for i, (pole, gain, b, p) in enumerate(
        zip(poles, gains, fractions.section_residues, fractions.section_poles_rad_s), start=1
    ):
        fields.append(StField(f"Pole{i}", pole, "-", f"(1 - p{i}*T/2) / (1 + p{i}*T/2), p{i} = {p:.6g} rad/s"))
        gain_meaning = f"(B{i}*T/2) / (1 + p{i}*T/2), B{i} = {b:.6g} rpm/s, on ErrorSum"
        fields.append(StField(f"Gain{i}", gain, "rpm", gain_meaning))
    reference = centring_reference_filter()
    (corner,) = -reference.poles_rad_s.real
    half = period_s / 2.0
    reference_pole = round_to_precision((1.0 - corner * half) / (1.0 + corner * half), precision)
    reference_gain = round_to_precision(reference.gain * half / (1.0 + corner * half), precision)
    fields.append(StField("ReferencePole", reference_pole, "-",
                          f"(1 - c*T/2) / (1 + c*T/2), reference filter c / (s + c), c = {corner:.6g} rad/s"))
    fields.append(StField("ReferenceGain", reference_gain, "-", "(c*T/2) / (1 + c*T/2), on r[k] + r[k-1]"))
    return ControllerDesign(
        key="centering",
        st_type="ST_CentringControllerDesign",
        precision=precision,
        sample_period_s=period_s,
        continuous=controller,
        fractions=fractions,
        integrator_gain=ig,
        poles=poles,
        gains=gains,
        fields=tuple(fields),
        input_unit="mm/rpm",
        output_unit="mm",
        reference_filter=reference,
        reference_pole=reference_pole,
        reference_gain=reference_gain,
    )
