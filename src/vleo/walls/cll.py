"""The Cercignani-Lampis-Lord wall (docs/cll.md): normal energy accommodation alpha_n and tangential momentum
accommodation sigma_t; (1, 1) is the diffuse wall at T_w, (0, 0) the specular one.

Parameters: `CllSurface(alpha_n, sigma_t, wall_temperature_K)`. DSMC re-emission:
`vleo.walls.cll_kernel.reflect_cll` (njit). Panel stress: the exact free-molecular stress of that kernel on a flat
panel (`vleo.physics.cll`, heat not modelled)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from vleo import paper
from vleo.walls.law import WallLaw, WallParameter, check_unit_interval, check_wall_temperature, pad_kernel_params
from vleo.walls.panel import PanelStress, panel_totals

KERNEL_ID = 1


@dataclass(frozen=True)
class CllSurface:
    """Cercignani-Lampis-Lord wall (docs/cll.md): normal energy accommodation alpha_n and tangential
    momentum accommodation sigma_t, both in [0, 1]. (1, 1) is the diffuse wall at T_w, (0, 0) specular."""

    model: ClassVar[str] = "cll"
    alpha_n: float
    sigma_t: float
    wall_temperature_K: float = paper.WALL_TEMPERATURE_K

    def __post_init__(self):
        for name in ("alpha_n", "sigma_t"):
            check_unit_interval(name, getattr(self, name))
        check_wall_temperature(self.wall_temperature_K)


def kernel_params(surface: CllSurface) -> tuple:
    """(alpha_n, sigma_t, 0, 0): the order `reflect_cll` takes them in."""
    return pad_kernel_params(surface.alpha_n, surface.sigma_t)


def panel_stress(normals, areas, lit, centres, u, ref, rot, atm, surface: CllSurface, table=None) -> PanelStress:
    """The exact CLL panel loads: the body turned by rot (rot @ u = +x) into `cll_panel_forces`' free stream, the
    forces turned back (the CLL panel stress is isotropic about n); no heat flux (nan). table: unused."""
    from vleo.physics.cll import cll_panel_forces

    forces = cll_panel_forces(normals @ rot.T, areas * lit, atm, surface.alpha_n, surface.sigma_t,
                              surface.wall_temperature_K, 0.0) @ rot
    return panel_totals(normals, areas, forces, centres, ref)


LAW = WallLaw(
    name="cll", kernel_id=KERNEL_ID, surface_type=CllSurface,
    parameters=(WallParameter("alpha_n", "--alpha-n", "normal energy accommodation alpha_n in [0, 1]"),
                WallParameter("sigma_t", "--sigma-t", "tangential momentum accommodation sigma_t in [0, 1]")),
    kernel_params=kernel_params, panel_stress=panel_stress,
    energy_conserved=lambda s: bool(s.alpha_n == 0.0 and s.sigma_t == 0.0),
    label=lambda s: f"CLL alpha_n = {s.alpha_n:g}, sigma_t = {s.sigma_t:g}",
    conditional_mean=False,
    doc="Cercignani-Lampis-Lord wall: normal energy accommodation alpha_n, tangential momentum accommodation "
        "sigma_t (docs/cll.md)")
