"""What the wall laws' panel stress entries return, and the totals of per-panel forces (numpy, loaded when they run)."""

from __future__ import annotations

from collections import namedtuple

# per panel: force (P, 3) in N, pressure (P,) and shear (P,) in Pa; in total: force (3,) N, moment about the
# reference point (3,) N m, heat into the wall (W; nan where the law's panel model gives none)
PanelStress = namedtuple("PanelStress", ["forces", "pressure", "shear", "force", "moment", "heat"])


def panel_totals(normals, areas, forces, centres, ref) -> PanelStress:
    """PanelStress of per-panel forces (N) on panels of outward normals and areas with load points `centres`:
    total force, moment about ref, per-panel pressure and shear; no heat flux (nan)."""
    import numpy as np  # here, not at import: the wall-law registry (read by the CLI's parser) stays numpy-free

    normal_part = np.einsum("ij,ij->i", forces, normals)
    shear = np.linalg.norm(forces - normal_part[:, None] * normals, axis=1) / areas
    return PanelStress(forces, -normal_part / areas, shear, forces.sum(axis=0),
                       np.cross(centres - ref, forces).sum(axis=0), float("nan"))
