"""The brief's models as the design holds them (brief sections 1, 3.5 and 4)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from tools.design.models import (
    BELT,
    actuator_plant,
    brief_centring_controller_at_1rpm,
    centring_controller_at_1rpm,
    centring_reference_filter,
    centring_plant_per_rpm,
    position_controller,
    positioned_actuator,
)


def _tf_value(model, s: complex) -> complex:
    tf = model.tf()
    return complex(tf(s))


@pytest.mark.parametrize("s", [0.3j, 5j, 40j, 700j, -3.0 + 2j])
def test_factored_form_evaluates_like_its_python_control_transfer_function(s: complex) -> None:
    for model in (actuator_plant(), position_controller(), centring_plant_per_rpm(), centring_controller_at_1rpm()):
        assert complex(model(s)) == pytest.approx(_tf_value(model, s), rel=1e-9)
        ss_value = complex(model.ss()(s))
        assert ss_value == pytest.approx(_tf_value(model, s), rel=1e-9)


def test_actuator_plant_is_an_integrator_with_a_double_valve_pole_at_80_hz() -> None:
    g = actuator_plant()
    poles = np.sort(np.abs(g.poles_rad_s))
    assert poles[0] == 0.0
    assert poles[1:] == pytest.approx([500.0, 500.0])
    assert 500.0 / (2 * math.pi) == pytest.approx(80.0, abs=0.5)
    # 3.635e5 / (s (s+500)^2): at low frequency |G| -> 3.635e5 / (500^2 w)
    assert abs(g(1j * 0.01)) == pytest.approx(3.635e5 / 500.0**2 / 0.01, rel=1e-4)


def test_positioned_actuator_is_flat_below_1_hz() -> None:
    g = positioned_actuator()
    for f_hz in (0.01, 0.1, 1.0):
        assert 20 * math.log10(abs(g(2j * math.pi * f_hz))) == pytest.approx(0.0, abs=1.0)


def test_centring_plant_is_twice_the_brief_gain_4061e4_per_rpm() -> None:
    """Brief: Gp = 4.061e4 (s+50)(s+10) / (s (s+550)^2 (s+19)(s^2+41.8 s+484)) n with its factor 0.5;
    the application's logic moves both pistons (dxi_ref reaches the roller whole): twice that."""
    gp = centring_plant_per_rpm()
    s = 0.7j
    brief = 4.061e4 * (s + 50) * (s + 10) / (s * (s + 550) ** 2 * (s + 19) * (s**2 + 41.8 * s + 484))
    assert complex(gp(s)) == pytest.approx(2.0 * brief, rel=1e-3)


def test_belt_speed_and_ripple_frequency_at_150_km_h() -> None:
    assert float(BELT.roller_speed_rpm(150.0)) == pytest.approx(795.8, abs=0.1)
    assert float(BELT.ripple_frequency_hz(150.0)) == pytest.approx(7.4, abs=0.05)


def test_describe_prints_the_factored_form() -> None:
    assert position_controller().describe() == "5120 (s + 0.67) / (s (s + 160))"
    assert centring_controller_at_1rpm().describe() == "20000 (s + 0.5) / (s (s + 10) (s + 20))"
    assert brief_centring_controller_at_1rpm().describe() == "358.4 (s + 0.2) (s + 0.02) / (s (s + 3.2) (s + 0.32))"
    assert centring_reference_filter().describe() == "0.5 / (s + 0.5)"
