"""The gas-surface interaction laws ("wall laws") and their registry.

A law is one `vleo.walls.law.WallLaw`: its name, its parameter record (a frozen dataclass), its panel stress entry
(the panel model, vleo.aero) and its njit re-emission (the DSMC, through `vleo.walls.kernel.reemit`). The command
line, the DSMC and the panel model take the list of laws from `WALL_LAWS`; docs/contributing.md, "Adding a wall
law", shows how one is added. This module and the laws' parameter modules import no numpy (the CLI's parser reads them): a law's numba kernel
(`*_kernel.py`) and its panel quadrature are imported where they run."""

from __future__ import annotations

from vleo import paper
from vleo.errors import VleoInputError
from vleo.walls import cll, maxwell
from vleo.walls.cll import CllSurface
from vleo.walls.law import WallLaw, check_unit_interval
from vleo.walls.maxwell import Surface

WALL_LAWS: dict[str, WallLaw] = {law.name: law for law in (maxwell.LAW, cll.LAW)}
WALL_MODELS = tuple(WALL_LAWS)
DEFAULT_WALL = "maxwell"


def wall_law(name: str) -> WallLaw:
    """The registered law called `name`; VleoInputError naming the registered ones otherwise."""
    if name not in WALL_LAWS:
        raise VleoInputError(f"unknown wall model {name!r} (use one of {', '.join(WALL_MODELS)})")
    return WALL_LAWS[name]


def law_of(surface) -> WallLaw:
    """The law whose parameter record `surface` is; VleoInputError for anything else."""
    for law in WALL_LAWS.values():
        if type(surface) is law.surface_type:
            return law
    raise VleoInputError(f"not a wall of a registered law ({', '.join(WALL_MODELS)}): {surface!r}")


def parameter_names() -> tuple[str, ...]:
    """Every law's coefficient names, in registry order."""
    return tuple(p.name for law in WALL_LAWS.values() for p in law.parameters)


def make_surface(wall_model: str = DEFAULT_WALL, wall_temperature_K: float = paper.WALL_TEMPERATURE_K,
                 names=None, **coefficients):
    """The parameter record of law `wall_model` from loose values, e.g. make_surface("cll", alpha_n=0.5,
    sigma_t=1.0).

    `coefficients`: values of any law's parameters, None meaning "not given"; the law's own are required, the other
    laws' must be None. `names` maps a parameter (or "wall_model") to the name used in messages (e.g. {"alpha_n":
    "--alpha-n"}). VleoInputError for an unknown model or parameter, a missing or a foreign coefficient, or a
    value outside [0, 1]."""
    names = {k: (names or {}).get(k, k) for k in ("wall_model",) + parameter_names()}
    if wall_model not in WALL_LAWS:
        raise VleoInputError(f"{names['wall_model']} must be {' or '.join(WALL_MODELS)}, got {wall_model!r}")
    unknown = sorted(set(coefficients) - set(parameter_names()))
    if unknown:
        raise VleoInputError(f"unknown wall coefficient {unknown[0]!r} (known: {', '.join(parameter_names())})")
    law = WALL_LAWS[wall_model]
    own = [p.name for p in law.parameters]
    for other in WALL_LAWS.values():
        for p in other.parameters:
            v = coefficients.get(p.name)
            if p.name not in own and v is not None:
                raise VleoInputError(f"{names[p.name]} {v!r} belongs to the {other.name} wall, not to "
                                     f"{names['wall_model']} {wall_model}")
    values = []
    for k in own:
        v = coefficients.get(k)
        if v is None:
            raise VleoInputError(f"{names[k]} is required with {names['wall_model']} {wall_model}")
        check_unit_interval(names[k], v)
        values.append(float(v))
    return law.surface_type(*values, wall_temperature_K)


__all__ = ["WALL_LAWS", "WALL_MODELS", "DEFAULT_WALL", "CllSurface", "Surface", "WallLaw", "law_of", "make_surface",
           "parameter_names", "wall_law"]
