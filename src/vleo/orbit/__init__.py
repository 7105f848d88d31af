"""Orbit decay through NRLMSISE-00 and the solar cycle: lifetime of a circular orbit from a start altitude to
re-entry, with orbit-averaged drag from a pluggable drag model (see docs/orbit.md)."""

from vleo.orbit.aero_drag import AeroPanel, dsmc_scaled_aero
from vleo.orbit.decay import (
    DecayResult,
    circular_speed,
    corotation_factor,
    decay,
    decay_density,
    drag_power_per_mass,
    semi_major_axis_rate,
)
from vleo.orbit.drag import (
    ConstantCdA,
    DragModel,
    Scaled,
    SentmanMesh,
    cda_from_result,
    constant_from_json,
    dsmc_scaled_panel,
    scaled,
)
from vleo.orbit.msis import MsisGrid, clear_cache
from vleo.orbit.solar import CONSTANT_SCENARIOS, SCENARIO_NAMES, SolarScenario, scenario

__all__ = [
    "AeroPanel",
    "CONSTANT_SCENARIOS",
    "SCENARIO_NAMES",
    "ConstantCdA",
    "DecayResult",
    "DragModel",
    "MsisGrid",
    "Scaled",
    "SentmanMesh",
    "SolarScenario",
    "cda_from_result",
    "circular_speed",
    "clear_cache",
    "constant_from_json",
    "corotation_factor",
    "decay",
    "decay_density",
    "decay_table",
    "drag_power_per_mass",
    "dsmc_scaled_aero",
    "dsmc_scaled_panel",
    "load_body",
    "scaled",
    "scenario",
    "semi_major_axis_rate",
]


def __getattr__(name):  # the table pulls in pandas only when used
    if name in ("decay_table", "load_body"):
        from vleo.orbit import table
        return getattr(table, name)
    raise AttributeError(name)
