"""What a wall law hands to the rest of vleo (`WallLaw`), and the range checks its parameters share.

No numpy, numba or scipy at import: the registry (`vleo.walls`) is imported by the command line's parser and by the
light workflow adapters, so a law's numba kernels and its panel quadrature are imported where they are used."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from vleo.errors import VleoInputError

N_KERNEL_PARAMS = 4  # floats every law hands to the DSMC kernel (records.Wall.params): one compiled signature


@dataclass(frozen=True)
class WallParameter:
    """One coefficient of a law: its field on the parameter record, its command-line option, and its help."""

    name: str
    option: str
    help: str


@dataclass(frozen=True)
class WallLaw:
    """A gas-surface interaction law, as the registry lists it.

    name: what users write (`--wall-model`, `make_surface`, the JSON's wall_model).
    kernel_id: the id `vleo.walls.kernel.reemit` branches on (the DSMC's njit re-emission).
    surface_type: the frozen dataclass of the law's coefficients and wall temperature (`model` = name).
    parameters: its coefficients in the order of `surface_type`'s fields, each in [0, 1].
    kernel_params(surface): the N_KERNEL_PARAMS floats the law's njit re-emission reads (records.Wall.params).
    panel_stress(normals, areas, lit, centres, u, ref, rot, atm, surface, table): the panel model's entry, a
        `vleo.walls.panel.PanelStress`.
    energy_conserved(surface): True when every re-emission keeps the speed (the DSMC's speed check is then exact).
    label(surface): a short human-readable description (figure titles, messages).
    conditional_mean: the law's expected re-emission exists in `vleo.walls.kernel.expected_reemission` (the DSMC's
        Rao-Blackwellised wall tally, variance reduction "wall").
    doc: one line for help texts."""

    name: str
    kernel_id: int
    surface_type: type
    parameters: tuple[WallParameter, ...]
    kernel_params: Callable
    panel_stress: Callable
    energy_conserved: Callable
    label: Callable
    conditional_mean: bool
    doc: str


def check_unit_interval(name: str, value) -> None:
    """VleoInputError unless value is a finite number in [0, 1]."""
    try:
        ok = bool(math.isfinite(float(value)) and 0.0 <= float(value) <= 1.0)
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise VleoInputError(f"{name} must be in [0, 1], got {value!r}")


def check_wall_temperature(value) -> None:
    """VleoInputError unless the wall temperature is finite and > 0 K."""
    if not math.isfinite(value) or value <= 0:
        raise VleoInputError(f"wall temperature must be > 0 K, got {value!r}")


def pad_kernel_params(*values) -> tuple:
    """The law's kernel floats padded with zeros to N_KERNEL_PARAMS."""
    return tuple(float(v) for v in values) + (0.0,) * (N_KERNEL_PARAMS - len(values))
