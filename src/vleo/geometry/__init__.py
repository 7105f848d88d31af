"""3D bodies for the DSMC: reference cylinder, profile shapes (a)(b)(c), rings (1)(2)(3), mesh facts.
Renderings live in `vleo.plots.bodies`.

Importing the package is cheap: the names below load their submodule (and trimesh / manifold3d) on
first use. Code inside vleo imports the submodules directly (`vleo.geometry.bodies`, `.build`, ...); the
profile I/O names are re-exported from `vleo.design.profile_io` for compatibility."""

from __future__ import annotations

import importlib

_WHERE = {
    "vleo.geometry.resolution": ("MeshResolution",),
    "vleo.geometry.bodies": ("body_from_profile", "equal_area_scale", "extrude_cylinder",
                             "extrude_square", "reference_cylinder", "revolve_profile"),
    "vleo.geometry.meshinfo": ("mesh_info", "projected_area", "write_body"),
    "vleo.design.profile_io": ("SHAPES", "profile_a_ref", "profile_volume", "read_profile_csv",
                               "synthetic_profile", "validate_profile"),
    "vleo.geometry.rings": ("RingDesign", "ring_design", "ring_mesh", "specular_drag_area",
                            "trace_meridional_rays"),
}
_MODULE_OF = {name: module for module, names in _WHERE.items() for name in names}

__all__ = list(_MODULE_OF)


def __getattr__(name: str):
    try:
        module = _MODULE_OF[name]
    except KeyError:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value  # later look-ups skip __getattr__
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
