"""The parallel Tustin realizations: partial fractions, coefficients, precision."""
from __future__ import annotations

import math

import control as ct
import numpy as np
import pytest

from tools.design.discretize import centring_design, partial_fractions, position_design
from tools.design.models import centring_controller_at_1rpm, position_controller

T = 1.0e-3


def test_position_partial_fractions_are_the_fixed_a_b_p() -> None:
    fr = partial_fractions(position_controller())
    assert fr.integrator_residue == pytest.approx(21.44, rel=1e-12)
    assert fr.section_residues == pytest.approx((5098.56,), rel=1e-12)
    assert fr.section_poles_rad_s == pytest.approx((160.0,), rel=1e-12)


@pytest.mark.parametrize("controller", [position_controller(), centring_controller_at_1rpm()], ids=["xi", "eta"])
def test_partial_fractions_sum_back_to_the_controller(controller) -> None:
    fr = partial_fractions(controller)
    s = 1j * np.logspace(-3, 3, 50)
    assert fr(s) == pytest.approx(controller(s), rel=1e-10)


def test_position_coefficients_follow_the_fb_formulas_in_float32() -> None:
    d = position_design()
    a, b, p = 21.44, 5098.56, 160.0
    assert d.precision == "REAL"
    assert d.field_value("IntegratorGain") == float(np.float32(a * T / 2))
    assert d.field_value("LagPole") == float(np.float32((1 - p * T / 2) / (1 + p * T / 2)))
    assert d.field_value("LagGain") == float(np.float32((b * T / 2) / (1 + p * T / 2)))
    assert d.field_value("SamplePeriod_s") == float(np.float32(T))


def test_centring_coefficients_are_lreal_and_its_poles_sit_close_to_one() -> None:
    d = centring_design()
    assert d.precision == "LREAL"
    assert [f.name for f in d.fields] == ["SamplePeriod_s", "IntegratorGain", "Pole1", "Gain1", "Pole2", "Gain2",
                                          "ReferencePole", "ReferenceGain"]
    assert 1.0 - d.field_value("Pole1") == pytest.approx(2.0e-2, rel=0.01)  # p1 = 20 rad/s
    assert 1.0 - d.field_value("Pole2") == pytest.approx(1.0e-2, rel=0.01)  # p2 = 10 rad/s
    assert 1.0 - d.field_value("ReferencePole") == pytest.approx(5.0e-4, rel=0.01)  # c = 0.5 rad/s
    # the reference filter has unit gain at DC: a + 2 g = 1
    assert d.field_value("ReferencePole") + 2.0 * d.field_value("ReferenceGain") == pytest.approx(1.0, abs=1e-15)
    # Sum of the sections' and the integrator's direct gains: the Tustin image's gain at z -> inf
    # equals Gc's Tustin value at s = 2/T, a second route to the same numbers.
    tustin = ct.c2d(ct.ss(centring_controller_at_1rpm().tf()), T, method="tustin")
    direct = float(np.asarray(tustin.D)[0, 0])
    assert d.integrator_gain + sum(d.gains) == pytest.approx(direct, rel=1e-9)


@pytest.mark.parametrize("make", [position_design, centring_design], ids=["position", "centering"])
def test_state_space_of_the_realization_has_the_recursion_response(make) -> None:
    d = make()
    w = np.logspace(-2, math.log10(0.9 * math.pi / T), 40)
    z = np.exp(1j * w * T)
    assert np.asarray(d.state_space()(z)).ravel() == pytest.approx(d.frequency_response(w), rel=1e-9)


@pytest.mark.parametrize("make", [position_design, centring_design], ids=["position", "centering"])
def test_realization_equals_python_control_tustin_of_the_controller(make) -> None:
    d = make()
    tustin = ct.c2d(ct.ss(d.continuous.tf()), T, method="tustin")
    w = np.logspace(-1, 2.5, 30)
    reference = np.asarray(tustin(np.exp(1j * w * T))).ravel()
    # float32 rounding of the position coefficients is the only difference allowed
    tolerance = 1e-5 if d.precision == "REAL" else 1e-9
    assert d.frequency_response(w) == pytest.approx(reference, rel=tolerance)
