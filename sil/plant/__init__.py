"""The plant simulator of the tyre test bench's belt control (brief section 3).

    from sil.plant import build_plant, PlantParams, robust_params
    plant = build_plant()                      # the default bench
    plant = build_plant(load_params("what-if.toml"))

`build_plant` returns a `PlantModel` (sil/plant/interface.py) whose step and
output kernels (numba, nopython, allocation-free) the rig calls each 1 ms
scan. docs/plant.md describes the model, its equations and parameters.
"""
from __future__ import annotations

from sil.plant.kernel_cache import purge_stale_cache

purge_stale_cache()  # before any kernel module loads its cache

from sil.plant.interface import PlantModel  # noqa: E402
from sil.plant.params import (BeltParams, CylinderParams, DriveParams, IntegrationParams,  # noqa: E402
                              OilParams, PlantParams, SensorParams, SupplyParams, ValveParams, ValveTypeParams,
                              load_params, params_from_dict, robust_params, to_vector)
from sil.plant.sensors import AnalogChannel, SensorRanges, seed_plant  # noqa: E402

PLANT_NAME = "tyre-test-bench"

__all__ = [
    "build_plant", "PlantModel", "PlantParams", "SupplyParams", "OilParams", "ValveTypeParams", "ValveParams",
    "CylinderParams", "BeltParams", "DriveParams", "SensorParams", "IntegrationParams", "robust_params",
    "load_params", "params_from_dict", "to_vector", "seed_plant", "SensorRanges", "AnalogChannel",
    "valve_velocity_table", "drift_per_turn_mm",
]


def build_plant(params: PlantParams | None = None) -> PlantModel:
    """The bench as a PlantModel: default parameters unless given."""
    from sil.plant import model
    from sil.plant.equilibrium import initial_state

    params = params or PlantParams()
    vector = to_vector(params)
    return PlantModel(PLANT_NAME, model.INPUTS, model.OUTPUTS, vector, initial_state(params, vector),
                      model.step, model.output, model.step_c, model.output_c, model.default_inputs())


def valve_velocity_table(params: PlantParams | None = None) -> list[dict]:
    """Constant-command velocities of the free pistons, model beside bench (brief 3.6)."""
    from sil.plant.calibration import valve_velocity_table as table

    return table(params)


def drift_per_turn_mm(misalignment_mm: float, roller_speed_rpm: float, params: PlantParams | None = None) -> float:
    """The drift law's belt walk per roller turn [mm] (brief 3.5)."""
    from sil.plant.calibration import drift_per_turn_mm as drift

    return drift(misalignment_mm, roller_speed_rpm, params)
