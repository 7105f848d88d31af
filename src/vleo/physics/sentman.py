"""Sentman's free-molecular panel force (paper Appendix A), in 3D and vectorised over panels and species."""

from __future__ import annotations

import numpy as np
from scipy.special import erf

from vleo.errors import VleoInputError
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.frames import flow_direction, lift_direction
from vleo.physics.surface import momentum_accommodation


def sentman_coefficient_vector(n_in, u, s, sigma, sigma_p, tw_over_ti):
    """Force coefficient vector per unit area, on q = rho V^2 / 2  # paper Eq. (A.1, "sentman")

    The scalar dC/dA of Eq. (A.1) along a direction d equals d . C with
      C = sigma P u_t + [(2 - sigma') gamma P + (2 - sigma') Q / (2 s^2)
          + sigma'/2 sqrt(Tw/Ti) (gamma sqrt(pi)/s Q + exp(-gamma^2 s^2)/s^2)] n_in,
    gamma = u . n_in, u_t = u - gamma n_in (so epsilon k + eta t = d . u_t), P = gamma (1 + erf(gamma s))
    + exp(-gamma^2 s^2)/(s sqrt(pi)), Q = 1 + erf(gamma s).

    n_in: (..., 3) inward unit normals; u: (3,) unit flow direction (gas velocity relative to the body).
    s, sigma, sigma_p, tw_over_ti broadcast against n_in[..., 0]. Returns (..., 3).
    """
    n_in = np.asarray(n_in, dtype=float)
    u = np.asarray(u, dtype=float)
    gamma = n_in @ u
    u_t = u - gamma[..., None] * n_in
    gs = gamma * s
    Q = 1.0 + erf(gs)
    E = np.exp(-gs * gs)
    P = gamma * Q + E / (s * np.sqrt(np.pi))
    normal = ((2.0 - sigma_p) * gamma * P + (2.0 - sigma_p) * Q / (2.0 * s**2)
              + 0.5 * sigma_p * np.sqrt(tw_over_ti) * (gamma * np.sqrt(np.pi) / s * Q + E / s**2))
    tangential = sigma * P
    return tangential[..., None] * u_t + normal[..., None] * n_in


def panel_forces(normals_out, areas, atm: Atmosphere, surface, aoa_deg: float = 0.0,
                 model: str = "appendix_b") -> np.ndarray:
    """Force vector (N) on each panel of a convex body, summed over the species of `atm`.

    model = "appendix_b": sigma, sigma' per panel and species from alpha_T, g (paper Appendix B, as the
            paper's optimiser does).
    model = "sentman": Sentman's mix, a fraction g re-emitted diffusely at the wall temperature
            (sigma = sigma' = 1), the rest specular (sigma = sigma' = 0); exact for PICLas' Maxwell wall
            (vleo.walls.maxwell) when alpha_T = 1. ("maxwell" is that wall, for every alpha_T: vleo.aero.)
    """
    normals_out = np.asarray(normals_out, dtype=float)
    areas = np.asarray(areas, dtype=float)
    n_in = -normals_out
    u = flow_direction(aoa_deg)
    gamma = n_in @ u
    eps = np.sqrt(np.clip(1.0 - gamma**2, 0.0, None))
    tw_ti = surface.wall_temperature_K / atm.temperature_K
    total = np.zeros_like(n_in)
    for s_k, q_k in zip(atm.speed_ratios, 0.5 * atm.partial_densities * atm.velocity_m_s**2):
        if model == "appendix_b":
            sig, sig_p = momentum_accommodation(surface.alpha_t, surface.g, gamma, eps, s_k, tw_ti)
            c = sentman_coefficient_vector(n_in, u, s_k, sig, sig_p, tw_ti)
        elif model == "sentman":
            c_d = sentman_coefficient_vector(n_in, u, s_k, 1.0, 1.0, tw_ti)
            c_s = sentman_coefficient_vector(n_in, u, s_k, 0.0, 0.0, tw_ti)
            c = surface.g * c_d + (1.0 - surface.g) * c_s
        else:
            raise VleoInputError(f"unknown Sentman model {model!r} (use 'appendix_b' or 'sentman')")
        total += q_k * areas[:, None] * c
    return total


def mesh_forces(mesh, atm: Atmosphere, surface, aoa_deg: float = 0.0,
                model: str = "appendix_b") -> dict:
    """Drag and lift (N) of a convex triangle mesh (trimesh.Trimesh or (vertices, faces))."""
    if isinstance(mesh, tuple):
        vertices, faces = (np.asarray(a) for a in mesh)
        tri = vertices[faces]
        cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        areas = 0.5 * np.linalg.norm(cross, axis=1)
        normals = cross / (2.0 * areas[:, None])
    else:
        areas, normals = mesh.area_faces, mesh.face_normals
    f = panel_forces(normals, areas, atm, surface, aoa_deg, model).sum(axis=0)
    return {
        "force_N": f,
        "drag_N": float(f @ flow_direction(aoa_deg)),
        "lift_N": float(f @ lift_direction(aoa_deg)),
    }
