"""A variation of the bench for the scenarios that build it: plant parameters,
noise seed, tyre load, set from outside without changing any scenario's
signature (`run(plc)`).

    with varied(Variation(plant={"supply": {"supply_pressure_bar": 125.0}}, seed=7)):
        result = get_scenario("tensioning").run(plc)

`bench_rig` (sil/scenarios/bench.py) lays the active variation's plant
overrides over its own (a scenario's own overrides win where both name the
same field: they are what the experiment is about, such as the belt taken
off for a free-travel ramp) and takes its seed; scenarios that load a tyre
read `tyre_load_n` and `tyre_slip_deg`. Variations nest: the inner one applies inside its block,
the outer one again after it. The active variation is a context variable, so
threads and asyncio tasks each see their own.
"""
from __future__ import annotations

from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass, field
from typing import Any, Iterator, Mapping


@dataclass(frozen=True)
class Variation:
    """What differs from the default bench in one run."""

    plant: Mapping[str, Any] = field(default_factory=dict)  # nested PlantParams overrides (TOML shape)
    seed: int | None = None  # noise seed of the rig (None: the scenario's own)
    tyre_load_n: float | None = None  # vertical tyre load on the running belt [N] (None: the scenario's own)
    tyre_slip_deg: float | None = None  # the tyre's slip (drift) angle [deg] (None: the scenario's own)


NO_VARIATION = Variation()
_ACTIVE: ContextVar[Variation] = ContextVar("ttb_variation", default=NO_VARIATION)


def current_variation() -> Variation:
    """The variation in force (the default bench when none is)."""
    return _ACTIVE.get()


@contextmanager
def varied(variation: Variation) -> Iterator[Variation]:
    """Make `variation` the one in force inside the block."""
    token = _ACTIVE.set(variation)
    try:
        yield variation
    finally:
        _ACTIVE.reset(token)


def merge_overrides(base: Mapping[str, Any], over: Mapping[str, Any]) -> dict[str, Any]:
    """Nested dicts: `over`'s values replace `base`'s, table by table."""
    merged: dict[str, Any] = {key: dict(value) if isinstance(value, Mapping) else value for key, value in base.items()}
    for key, value in over.items():
        if isinstance(value, Mapping) and isinstance(merged.get(key), Mapping):
            merged[key] = merge_overrides(merged[key], value)
        else:
            merged[key] = dict(value) if isinstance(value, Mapping) else value
    return merged
