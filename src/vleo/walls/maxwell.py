"""PICLas' Maxwell wall (docs/design.md, "The wall model"): per hit, diffuse with probability g, else specular; a
diffuse molecule leaves in a wall-temperature direction with its energy accommodated by alpha_T.

Parameters: `Surface(alpha_t, g, wall_temperature_K)`. DSMC re-emission: `vleo.walls.maxwell_kernel.reflect` (njit;
its conditional mean `expected_reflection`). Panel stress: the exact integral of that kernel over a drifting
Maxwellian, tabulated in incidence (`vleo.walls.maxwell_table`) and assembled per panel
(`vleo.walls.maxwell_assemble`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from vleo import paper
from vleo.walls.law import WallLaw, WallParameter, check_unit_interval, check_wall_temperature, pad_kernel_params
from vleo.walls.panel import PanelStress

KERNEL_ID = 0


@dataclass(frozen=True)
class Surface:
    """PICLas-style wall: energy accommodation alpha_T and diffuse fraction g, both in [0, 1]."""

    model: ClassVar[str] = "maxwell"  # the wall-model name of the DSMC / panel model (not a field)
    alpha_t: float
    g: float
    wall_temperature_K: float = paper.WALL_TEMPERATURE_K

    def __post_init__(self):
        for name in ("alpha_t", "g"):
            check_unit_interval(name, getattr(self, name))
        check_wall_temperature(self.wall_temperature_K)


def kernel_params(surface: Surface) -> tuple:
    """(g, alpha_t, 0, 0): the order `reflect` and `expected_reflection` take them in."""
    return pad_kernel_params(surface.g, surface.alpha_t)


def panel_stress(normals, areas, lit, centres, u, ref, rot, atm, surface: Surface, table=None) -> PanelStress:
    """The exact panel loads of the tabulated kernel (`table`: a maxwell_table.WallTable of (atm, surface) to reuse;
    None: the process's shared one). rot is not needed: the table is a function of the incidence alone."""
    from vleo.walls.maxwell_assemble import assemble_tabulated
    from vleo.walls.maxwell_table import shared_wall_table

    if table is None:  # built once per (free stream, surface) in a process: an appendage case asks twice
        table = shared_wall_table(atm, surface)
    return PanelStress(*assemble_tabulated(normals, areas, lit, centres, u, ref, table.pressure_Pa, table.shear_Pa,
                                           table.heat_W_m2))


LAW = WallLaw(
    name="maxwell", kernel_id=KERNEL_ID, surface_type=Surface,
    parameters=(WallParameter("alpha_t", "--alpha-t", "energy accommodation alpha_T in [0, 1]"),
                WallParameter("g", "--g", "diffuse fraction g (PICLas MomentumACC) in [0, 1]")),
    kernel_params=kernel_params, panel_stress=panel_stress,
    energy_conserved=lambda s: bool(s.g == 0.0 or s.alpha_t == 0.0),
    label=lambda s: f"alpha_T = {s.alpha_t:g}, g = {s.g:g}",
    conditional_mean=True,
    doc="PICLas Maxwell wall: diffuse fraction g, energy accommodation alpha_T")
