"""The parameter set: TOML overlay, refusal of unknown keys, the flat vector."""
from __future__ import annotations

import math

import numpy as np
import pytest

from sil.errors import ConfigurationError
from sil.plant import PlantParams, load_params, robust_params
from sil.plant.params import (A_AREA_DW, A_AREA_UP, A_CONTACT, A_FS, A_OFFSET, BAR_PA, ETAB_START, P_ACT_EXT,
                              P_ACT_INT, P_ETAB_INV_STEP, P_ETAB_N, P_SUPPLY_PA, P_TANK_PA, ATMOSPHERE_BAR_ABS,
                              effective_bulk_modulus_pa, params_as_dict, to_vector)


def test_toml_overlay_changes_only_the_named_values(tmp_path):
    path = tmp_path / "what-if.toml"
    path.write_text("[supply]\nsupply_pressure_bar = 130\n[cylinder_int]\nstatic_friction_n = 2000.0\n")
    params = load_params(path)
    assert params.supply.supply_pressure_bar == 130.0
    assert params.cylinder_int.static_friction_n == 2000.0
    assert params.cylinder_ext == PlantParams().cylinder_ext
    assert params.valve_int == PlantParams().valve_int


@pytest.mark.parametrize("text, named", [
    ("[supply]\nsupply_presure_bar = 130\n", "supply.supply_presure_bar"),
    ("[valves]\noffset_pct = 1\n", "valves"),
    ("[belt]\ndrift_gain = 1.5\nwidth = 0.4\n", "belt.width"),
])
def test_unknown_keys_are_refused_by_name(tmp_path, text, named):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ConfigurationError, match=f"'{named}'"):
        load_params(path)


def test_wrong_types_and_impossible_values_are_refused(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('[supply]\nsupply_pressure_bar = "high"\n')
    with pytest.raises(ConfigurationError, match="supply.supply_pressure_bar"):
        load_params(path)
    path.write_text("[cylinder_ext]\nstatic_friction_n = 100.0\n")  # below the dynamic 500 N
    with pytest.raises(ConfigurationError, match="cylinder_ext.static_friction_n"):
        load_params(path)


def test_robust_set_differs_where_the_brief_asks():
    base, robust = PlantParams(), robust_params()
    assert robust.cylinder_ext.dynamic_friction_n != base.cylinder_ext.dynamic_friction_n
    assert robust.cylinder_int.static_friction_n != base.cylinder_int.static_friction_n
    assert robust.valve_ext.offset_pct != base.valve_ext.offset_pct
    assert robust.valve_int.port_b_gain != base.valve_int.port_b_gain
    assert robust.oil.air_content != base.oil.air_content
    assert robust.belt.structural_misalignment_mm != base.belt.structural_misalignment_mm
    assert robust.supply.supply_pressure_bar != base.supply.supply_pressure_bar


def test_vector_holds_si_values_at_named_indices():
    params = PlantParams()
    p = to_vector(params)
    assert p[P_SUPPLY_PA] == pytest.approx((140.0 + ATMOSPHERE_BAR_ABS) * BAR_PA)
    assert p[P_TANK_PA] == pytest.approx((1.0 + ATMOSPHERE_BAR_ABS) * BAR_PA)
    assert p[P_ACT_EXT + A_AREA_UP] == pytest.approx(50.3e-4, rel=1e-3)  # brief: S_up = 50.3 cm^2
    assert p[P_ACT_EXT + A_AREA_DW] == pytest.approx(40.1e-4, rel=2e-3)  # brief: S_dw = 40.1 cm^2
    assert p[P_ACT_EXT + A_CONTACT] == pytest.approx(29.5e-3)
    assert p[P_ACT_INT + A_CONTACT] == pytest.approx(33.4e-3)
    assert p[P_ACT_INT + A_FS] == params.cylinder_int.static_friction_n
    assert p[P_ACT_INT + A_OFFSET] == params.valve_int.offset_pct


def test_bulk_modulus_table_follows_the_formula():
    params = PlantParams()
    p = to_vector(params)
    pressures = np.linspace(1.0, 399.0, 997) * BAR_PA
    n = int(p[P_ETAB_N])
    table = p[ETAB_START:ETAB_START + 2 * n:2]  # (value, slope) pairs
    grid = np.arange(n) / p[P_ETAB_INV_STEP]
    interpolated = np.interp(pressures, grid, table)
    exact = effective_bulk_modulus_pa(pressures, params.oil)
    assert np.max(np.abs(interpolated / exact - 1.0)) < 2e-3


def test_bulk_modulus_has_the_expected_shape():
    oil = PlantParams().oil
    e = effective_bulk_modulus_pa(np.array([1.0, 10.0, 100.0, 300.0]) * BAR_PA, oil)
    assert np.all(np.diff(e) > 0.0), "air compresses away as pressure rises"
    assert e[0] < 0.1 * oil.bulk_modulus_bar * BAR_PA, "at 1 bar the air dominates"
    assert e[2] == pytest.approx(oil.bulk_modulus_bar * BAR_PA, rel=0.1), "at 100 bar nearly the oil's own modulus"


def test_params_round_trip_through_a_dict():
    from sil.plant import params_from_dict

    params = robust_params()
    assert params_from_dict(params_as_dict(params), PlantParams()) == params
    assert math.isfinite(float(np.sum(to_vector(params))))
