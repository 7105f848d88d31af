"""Attitude databases: the loads at every (angle of attack, sideslip) pair, one DataFrame row each."""

from __future__ import annotations

import numpy as np
import pandas as pd

from vleo.aero.loads import AeroMesh, canonical_model, check_model_surface, panel_loads
from vleo.errors import VleoInputError
from vleo.physics.atmosphere import Atmosphere
from vleo.walls import Surface
from vleo.walls.maxwell_table import wall_table


def database(mesh, atm: Atmosphere, surface: Surface, aoa_deg=0.0, sideslip_deg=0.0, model: str = "maxwell",
             ref_point=None, a_ref_m2: float | None = None, l_ref_m: float | None = None, shading="auto",
             shading_samples: int = 1, table=None) -> pd.DataFrame:
    """Loads on the grid aoa_deg x sideslip_deg (every pair; sideslip varies fastest). The mesh is
    prepared and the wall kernel tabulated once for all attitudes (or `table` reused). Columns:
    AeroLoads.row()."""
    model = canonical_model(model)
    check_model_surface(model, surface)
    aoa = np.atleast_1d(np.asarray(aoa_deg, dtype=float))
    beta = np.atleast_1d(np.asarray(sideslip_deg, dtype=float))
    if aoa.size == 0 or beta.size == 0:
        raise VleoInputError("need at least one angle of attack and one sideslip")
    for name, arr in (("angle of attack", aoa), ("sideslip", beta)):
        bad = arr[~np.isfinite(arr)]
        if bad.size:
            raise VleoInputError(f"{name} must be finite, got {bad[0]!r}")
    am = AeroMesh.from_mesh(mesh)
    if table is None and model == "maxwell":
        table = wall_table(atm, surface)
    rows = [panel_loads(am, atm, surface, a, b, model, ref_point, a_ref_m2, l_ref_m, shading, shading_samples,
                        table).row()
            for a in aoa for b in beta]
    return pd.DataFrame(rows)
