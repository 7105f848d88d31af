"""Drag models for the decay: anything with `cda_m2(atm: Atmosphere) -> float`, C_D A_ref (m^2) at the local
free stream. The decay tabulates it on a coarse altitude x epoch grid, never per integrator step."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol, runtime_checkable

import numpy as np

from vleo.errors import VleoInputError
from vleo.physics.atmosphere import Atmosphere


@runtime_checkable
class DragModel(Protocol):
    def cda_m2(self, atm: Atmosphere) -> float:
        """C_D A_ref in m^2 at the free stream `atm`."""


def _positive(name, v) -> float:
    try:
        v = float(v)
    except (TypeError, ValueError):
        raise VleoInputError(f"{name} must be a number, got {v!r}") from None
    if not np.isfinite(v) or v <= 0:
        raise VleoInputError(f"{name} must be finite and > 0, got {v!r}")
    return v


@dataclass(frozen=True)
class ConstantCdA:
    """C_D A_ref independent of the free stream (the paper's fixed beta)."""

    cda: float
    source: str = "constant"
    varies: bool = field(default=False, init=False)  # the decay skips tabulation when False

    def __post_init__(self):
        object.__setattr__(self, "cda", _positive("C_D A_ref (m^2)", self.cda))

    def cda_m2(self, atm: Atmosphere) -> float:
        return self.cda


def cda_from_result(result: dict) -> float:
    """C_D A_ref of a `vleo dsmc` result: its `cda_m2`, else `cd * a_ref_m2`."""
    if "cda_m2" in result:
        return _positive("cda_m2", result["cda_m2"])
    if "cd" in result and "a_ref_m2" in result:
        return _positive("cd", result["cd"]) * _positive("a_ref_m2", result["a_ref_m2"])
    raise VleoInputError("DSMC result has neither 'cda_m2' nor 'cd' and 'a_ref_m2'")


def constant_from_json(path) -> ConstantCdA:
    """ConstantCdA from a `vleo dsmc` RESULT.json."""
    import json

    try:
        data = json.loads(Path(path).read_text())
    except (OSError, ValueError) as exc:
        raise VleoInputError(f"cannot read DSMC result {str(path)!r}: {exc}") from None
    return ConstantCdA(cda_from_result(data), source=str(path))


@dataclass(frozen=True)
class SentmanMesh:
    """Sentman's panel model on a triangle mesh (flow along +x): drag_N / q = C_D A_ref, through
    vleo.physics.sentman.mesh_forces (exact for convex bodies; stand-in until `vleo.aero`)."""

    mesh: object
    surface: object  # vleo.walls.Surface
    model: str = "sentman"
    aoa_deg: float = 0.0
    varies: bool = field(default=True, init=False)

    def __post_init__(self):
        if isinstance(self.mesh, tuple):  # (vertices, faces)
            import trimesh

            object.__setattr__(self, "mesh", trimesh.Trimesh(*(np.asarray(a) for a in self.mesh), process=False))
        from vleo.geometry.intake import doubled_sheets

        object.__setattr__(self, "mesh", doubled_sheets(self.mesh))  # a two-sided sheet: one panel per side
        if self.model not in ("sentman", "appendix_b"):
            raise VleoInputError(f"unknown Sentman model {self.model!r} (use 'sentman' or 'appendix_b')")

    def cda_m2(self, atm: Atmosphere) -> float:
        from vleo.physics.sentman import mesh_forces

        return float(mesh_forces(self.mesh, atm, self.surface, self.aoa_deg, self.model)["drag_N"]
                     / atm.dynamic_pressure_Pa)

    def cda_m2_many(self, atms) -> np.ndarray:
        """cda_m2 of many free streams at once: the same panel sums as vleo.physics.sentman.panel_forces,
        batched over (atmosphere, species) rows (for the decay's C_D A table)."""
        from vleo.physics.frames import flow_direction
        from vleo.physics.sentman import sentman_coefficient_vector
        from vleo.physics.surface import momentum_accommodation

        areas, normals = np.asarray(self.mesh.area_faces), np.asarray(self.mesh.face_normals)
        n_in = -normals
        u = flow_direction(self.aoa_deg)
        gamma = n_in @ u
        # The drag component of Sentman's coefficient depends on a panel only through gamma = n_in . u
        # (u . u_t = 1 - gamma^2, and sigma, sigma' through gamma and epsilon = sqrt(1 - gamma^2)): panels of
        # equal gamma (to 1e-12; revolved and extruded bodies have few) are summed first, their areas added.
        _, first, inverse = np.unique(np.round(gamma, 12), return_index=True, return_inverse=True)
        areas = np.bincount(inverse.ravel(), areas)
        n_in, gamma = n_in[first], gamma[first]
        eps = np.sqrt(np.clip(1.0 - gamma**2, 0.0, None))
        s, q, tw, owner = [], [], [], []
        for i, atm in enumerate(atms):
            s.append(atm.speed_ratios)
            q.append(0.5 * atm.partial_densities * atm.velocity_m_s**2)
            tw.append(np.full(len(atm.species), self.surface.wall_temperature_K / atm.temperature_K))
            owner.append(np.full(len(atm.species), i))
        s, q, tw, owner = (np.concatenate(x) for x in (s, q, tw, owner))
        drag = np.zeros(len(s))
        step = max(1, int(2e6 // max(len(areas), 1)))
        for r0 in range(0, len(s), step):
            sl = slice(r0, r0 + step)
            sk, twk = s[sl, None], tw[sl, None]
            if self.model == "appendix_b":
                sig, sig_p = momentum_accommodation(self.surface.alpha_t, self.surface.g, gamma[None, :],
                                                    eps[None, :], sk, twk)
                c = sentman_coefficient_vector(n_in, u, sk, sig, sig_p, twk)
            else:
                g = self.surface.g
                c = (g * sentman_coefficient_vector(n_in, u, sk, 1.0, 1.0, twk)
                     + (1.0 - g) * sentman_coefficient_vector(n_in, u, sk, 0.0, 0.0, twk))
            drag[sl] = q[sl] * ((c @ u) * areas[None, :]).sum(axis=1)
        q_atm = np.array([atm.dynamic_pressure_Pa for atm in atms])
        return np.bincount(owner, drag, minlength=len(q_atm)) / q_atm


@dataclass(frozen=True)
class Scaled:
    """`base` times a constant factor (the body's DSMC/panel ratio at the study point)."""

    base: DragModel
    factor: float

    def __post_init__(self):
        object.__setattr__(self, "factor", _positive("drag scale factor", self.factor))

    @property
    def varies(self) -> bool:
        return getattr(self.base, "varies", True)

    def cda_m2(self, atm: Atmosphere) -> float:
        return self.factor * self.base.cda_m2(atm)

    def cda_m2_many(self, atms) -> np.ndarray:
        many = getattr(self.base, "cda_m2_many", None)
        base = many(atms) if many else np.array([self.base.cda_m2(a) for a in atms])
        return self.factor * np.asarray(base)


def scaled(model: DragModel, factor: float) -> Scaled:
    return Scaled(model, factor)


def dsmc_scaled_panel(mesh, surface, dsmc_cda_m2: float, reference_atm: Atmosphere | None = None,
                      model: str = "sentman") -> Scaled:
    """Panel model scaled so that it equals the DSMC C_D A_ref at the study free stream (default: the
    paper's 350 km Table 3), for non-convex bodies whose panel drag misses shadowing and re-reflections."""
    panel = SentmanMesh(mesh, surface, model)
    atm = reference_atm or Atmosphere.paper_350km()
    return Scaled(panel, _positive("DSMC C_D A_ref", dsmc_cda_m2) / panel.cda_m2(atm))
