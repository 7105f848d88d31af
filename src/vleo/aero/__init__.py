"""Exact, noise-free panel method of the DSMC's wall laws (vleo.walls: PICLas Maxwell, CLL) and the paper's Sentman
variants: forces, moments, coefficients and attitude databases of closed triangle meshes (docs/aero.md)."""

from vleo.aero.database import database
from vleo.aero.loads import MODELS, AeroLoads, AeroMesh, centre_of_pressure_x, panel_loads
from vleo.walls.maxwell_table import WallTable, wall_table

__all__ = [
           "MODELS",
           "AeroLoads",
           "AeroMesh",
           "WallTable",
           "centre_of_pressure_x",
           "database",
           "panel_loads",
           "wall_table",
]
