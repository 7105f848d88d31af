"""vleo: low-drag satellite geometries for Very Low Earth Orbit (Hild et al., Acta Astronautica)."""

__version__ = "0.1.0"
