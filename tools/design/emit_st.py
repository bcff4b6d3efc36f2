"""The generated DUT files: one STRUCT per controller, field defaults = coefficients.

The controller FB declares `Design : ST_...ControllerDesign;` and reads its
fields, so the ST never holds a hand-typed coefficient. Literals are printed
with the fewest digits that give back the exact stored value when a
compiler reads them (matiec passes the literal text to C, which parses it as
a double and converts it to float for a REAL: that path is checked).

The text is deterministic (no dates), so a test can regenerate it in memory
and compare it with the committed file.
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from tools.design.discretize import ControllerDesign, centring_design, position_design
from tools.errors import TtbError

__all__ = [
    "StaleDesignFiles",
    "st_literal",
    "dut_text",
    "dut_path",
    "generated_duts",
    "parse_st_fields",
    "stale_duts",
    "write_duts",
    "REPO_ROOT",
]

REPO_ROOT = Path(__file__).resolve().parents[2]
DUT_FOLDER = Path("plc") / "DUTs"
REGENERATE_HINT = "run `ttb design --write-st` to regenerate them"


class StaleDesignFiles(TtbError, RuntimeError):
    """The committed DUT files do not match the design."""

    exit_code = 1


def st_literal(value: float, precision: str) -> str:
    """Shortest decimal literal that reads back as exactly the stored value.

    REAL: the float32 value, also when read through a double (C's path);
    LREAL: the float64 value. Always with a decimal point, never an exponent
    (both ST compilers accept plain decimals).
    """
    if precision == "REAL":
        target = np.float32(value)
        shortest = np.format_float_positional(target, unique=True, trim="0")
        if np.float32(float(shortest)) == target:
            return _with_point(shortest)
        for digits in range(1, 60):
            text = np.format_float_positional(target, precision=digits, unique=False, trim="0")
            if np.float32(float(text)) == target and np.float32(text) == target:
                return _with_point(text)
    elif precision == "LREAL":
        target64 = float(value)
        text = np.format_float_positional(np.float64(target64), unique=True, trim="0")
        if float(text) == target64:
            return _with_point(text)
    raise ValueError(f"cannot print {value!r} as an exact {precision} literal")


def _with_point(text: str) -> str:
    return text if "." in text else text + ".0"


def _comment_safe(text: str) -> str:
    if "(*" in text or "*)" in text:
        raise ValueError(f"text would break an ST comment: {text!r}")
    return text


def _position_usage(design: ControllerDesign) -> list[str]:
    fr = design.fractions
    return [
        "Realization (used by FB_PositionController): parallel form",
        f"Gc = A/s + B/(s + p), A = {fr.integrator_residue:.6g} %/(mm s), B = {fr.section_residues[0]:.6g} %/(mm s),",
        f"p = {fr.section_poles_rad_s[0]:.6g} rad/s, each part by Tustin at T = SamplePeriod_s.",
        "Every scan, with e = reference - position [mm] and E = e[k] + e[k-1]:",
        "  Lag := LagPole * Lag + LagGain * E;",
        "  Integral := Integral + IntegratorGain * E;",
        "  Command := Integral + Lag; [%]",
        "the FB limits the command and stops the integrator from winding into",
        "the limit (clamping). REAL values are the float32 ones the PLC holds.",
    ]


def _centring_usage(design: ControllerDesign) -> list[str]:
    fr = design.fractions
    (b1, b2), (p1, p2) = fr.section_residues, fr.section_poles_rad_s
    (corner,) = -design.reference_filter.poles_rad_s.real
    return [
        "Realization: parallel form  Gc_eta n = A/s + B1/(s + p1) + B2/(s + p2),",
        f"A = {fr.integrator_residue:.6g} rpm/s, B1 = {b1:.6g} rpm/s, p1 = {p1:.6g} rad/s,",
        f"B2 = {b2:.6g} rpm/s, p2 = {p2:.6g} rad/s, each part by Tustin at T = SamplePeriod_s;",
        f"the reference through F(s) = c / (s + c), c = {corner:.6g} rad/s (the PI's zero: the",
        "reference step does not overshoot, disturbances meet the whole PI), by Tustin.",
        "How the centring FB must use the fields, every scan, all in LREAL",
        "(the reference filter's and the integrator's increments per scan are far",
        "below a REAL state's resolution):",
        "  1. Speed := the measured roller speed [rpm], its magnitude bounded",
        "     from below, its sign kept (in reverse the drift changes sign, and",
        "     the schedule with it); the 1/n schedule is undefined at standstill:",
        "     the bound and what the FB does below it are the FB's.",
        "  2. RefFiltered := ReferencePole * RefFiltered",
        "       + ReferenceGain * (EtaRef + PreviousEtaRef); PreviousEtaRef := EtaRef;",
        "     ScheduledError := (RefFiltered - Eta) / Speed; [mm/rpm]",
        "     the 1/n schedule acts AHEAD of the states, so the integrator's",
        "     state (in mm of dxi_ref) survives speed changes.",
        "  3. ErrorSum := ScheduledError + PreviousScheduledError;",
        "     PreviousScheduledError := ScheduledError;",
        "  4. Section1 := Pole1 * Section1 + Gain1 * ErrorSum;",
        "     Section2 := Pole2 * Section2 + Gain2 * ErrorSum;",
        "     IntegralNext := Integral + IntegratorGain * ErrorSum;",
        "  5. Unlimited := IntegralNext + Section1 + Section2; [mm]",
        "     DxiRef := Unlimited limited to at most +-4 mm (brief 2: bearings);",
        "     clamping anti-windup: while Unlimited > 4 mm, Integral :=",
        "     IntegralNext only if IntegralNext < Integral; while Unlimited < -4 mm,",
        "     only if IntegralNext > Integral; inside the range always.",
        "  6. When disabled: all four states to 0.0, DxiRef := 0.0, and the",
        "     reference filter at rest on the reference (RefFiltered := EtaRef,",
        "     PreviousEtaRef := EtaRef).",
        "tools/design/reference.py (CentringControllerReference) is this law in",
        "Python, for comparison with the compiled FB.",
    ]


USAGE = {"position": _position_usage, "centering": _centring_usage}
CONTROLLER_TEXT = {
    "position": lambda d: f"Gc_xi(s) = {d.continuous.describe()}",
    "centering": lambda d: f"Gc_eta(s) = {d.continuous.describe()} / n  (n roller speed [rpm])",
}


def dut_text(design: ControllerDesign) -> str:
    """The DUT file text for one controller design."""
    header = [
        f"Generated by `ttb design` (tools/design) from the {_title(design)} controller design",
        CONTROLLER_TEXT[design.key](design) + ";",
        "do not edit by hand: change tools/design/models.py and run",
        "`ttb design --write-st`; a test fails when this file and the design differ.",
    ] + USAGE[design.key](design)
    lines = ["(* " + _comment_safe(header[0])]
    lines += ["   " + _comment_safe(line) for line in header[1:]]
    lines[-1] += " *)"
    lines += ["TYPE", f"  {design.st_type} :", "  STRUCT"]
    for f in design.fields:
        literal = st_literal(f.value, design.precision)
        comment = _comment_safe(f"[{f.unit}] {f.meaning}")
        lines.append(f"    {f.name} : {design.precision} := {literal}; (* {comment} *)")
    lines += ["  END_STRUCT;", "END_TYPE", ""]
    return "\n".join(lines)


def _title(design: ControllerDesign) -> str:
    return "position" if design.key == "position" else "centring"


def dut_path(design: ControllerDesign, root: Path = REPO_ROOT) -> Path:
    return root / DUT_FOLDER / f"{design.st_type}.st"


def generated_duts() -> list[tuple[ControllerDesign, str]]:
    """Both designs with their DUT texts, computed in memory."""
    return [(d, dut_text(d)) for d in (position_design(), centring_design())]


_FIELD = re.compile(r"^\s*(\w+)\s*:\s*(REAL|LREAL)\s*:=\s*([-+]?[0-9.]+(?:[eE][-+]?[0-9]+)?)\s*;", re.MULTILINE)


def parse_st_fields(text: str) -> dict[str, tuple[str, float]]:
    """Field name -> (type, default value) of a generated STRUCT."""
    return {m.group(1): (m.group(2), float(m.group(3))) for m in _FIELD.finditer(text)}


def stale_duts(root: Path = REPO_ROOT) -> list[Path]:
    """The DUT files whose committed text differs from the design's (or are missing)."""
    stale = []
    for design, text in generated_duts():
        path = dut_path(design, root)
        if not path.is_file() or path.read_text(encoding="utf-8") != text:
            stale.append(path)
    return stale


def write_duts(root: Path = REPO_ROOT) -> list[Path]:
    """Regenerate the DUT files; returns those whose content changed."""
    changed = []
    for design, text in generated_duts():
        path = dut_path(design, root)
        if not path.is_file() or path.read_text(encoding="utf-8") != text:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text, encoding="utf-8")
            changed.append(path)
    return changed
