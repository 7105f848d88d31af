"""The wall-law registry (vleo.walls): every law has its entries, its parameters are range-checked, the DSMC and
the panel model agree on a convex body for every law, and the command line takes its choices from the registry."""

import dataclasses
import math

import numpy as np
import pytest
import trimesh

from vleo.aero import panel_loads
from vleo.dsmc import run_dsmc
from vleo.errors import VleoInputError
from vleo.physics.atmosphere import Atmosphere
from vleo.walls import WALL_LAWS, WALL_MODELS, law_of, make_surface, wall_law
from vleo.walls.law import N_KERNEL_PARAMS

LAWS = list(WALL_LAWS.values())
IDS = [law.name for law in LAWS]


def _surface(law, value=0.7):
    return law.surface_type(*(value for _ in law.parameters))


@pytest.mark.parametrize("law", LAWS, ids=IDS)
def test_every_law_has_its_entries(law):
    s = _surface(law)
    assert law.surface_type.model == law.name and law_of(s) is law and wall_law(law.name) is law
    fields = [f.name for f in dataclasses.fields(law.surface_type)]
    assert fields == [p.name for p in law.parameters] + ["wall_temperature_K"]
    assert all(p.option.startswith("--") and p.help for p in law.parameters)
    params = law.kernel_params(s)
    assert len(params) == N_KERNEL_PARAMS and all(isinstance(v, float) for v in params)
    assert callable(law.panel_stress) and isinstance(law.energy_conserved(s), bool) and law.label(s) and law.doc
    assert make_surface(law.name, **{p.name: 0.7 for p in law.parameters}) == s


def test_kernel_ids_are_distinct_and_the_names_one_each():
    assert len({law.kernel_id for law in LAWS}) == len(LAWS)
    assert WALL_MODELS == tuple(WALL_LAWS) and "maxwell" in WALL_MODELS and "piclas" not in WALL_MODELS


@pytest.mark.parametrize("law", LAWS, ids=IDS)
@pytest.mark.parametrize("bad", [-0.01, 1.01, math.nan, math.inf])
def test_parameters_must_lie_in_the_unit_interval(law, bad):
    for i in range(len(law.parameters)):
        values = [0.5] * len(law.parameters)
        values[i] = bad
        with pytest.raises(VleoInputError, match=law.parameters[i].name):
            law.surface_type(*values)
        with pytest.raises(VleoInputError):
            make_surface(law.name, **{p.name: v for p, v in zip(law.parameters, values)})


@pytest.mark.parametrize("law", LAWS, ids=IDS)
@pytest.mark.parametrize("tw", [0.0, -5.0, math.nan])
def test_wall_temperature_must_be_positive(law, tw):
    with pytest.raises(VleoInputError, match="wall temperature"):
        law.surface_type(*(0.5 for _ in law.parameters), tw)


def test_make_surface_refuses_another_laws_coefficients_and_unknown_ones():
    with pytest.raises(VleoInputError, match="belongs to the cll wall"):
        make_surface("maxwell", alpha_t=0.5, g=0.5, sigma_t=0.3)
    with pytest.raises(VleoInputError, match="unknown wall coefficient"):
        make_surface("maxwell", alpha_t=0.5, g=0.5, beta=0.3)
    with pytest.raises(VleoInputError, match="must be maxwell or cll"):
        make_surface("piclas", alpha_t=0.5, g=0.5)


@pytest.mark.parametrize("law", LAWS, ids=IDS)
def test_dsmc_and_panel_model_agree_on_a_convex_body(law):
    """On a convex body every particle hits at most once, so the DSMC estimates the panel model's exact
    integral of the same law: drag and lift within 4 standard errors, at an incidence that gives both."""
    atm = Atmosphere.paper_350km()
    box = trimesh.creation.box([0.3, 0.2, 0.1])
    surface = _surface(law, 0.6)
    d = run_dsmc(box, atm, surface, 400_000, seed=3, aoa_deg=20.0, threads=2)
    p = panel_loads(box, atm, surface, 20.0, model=law.name)
    assert abs(d.drag_N - p.drag_N) < 4.0 * d.drag_stderr_N
    assert abs(d.lift_N - p.lift_N) < 4.0 * d.lift_stderr_N + 1e-3 * abs(p.drag_N)
    assert d.to_dict()["wall_model"] == law.name


def test_the_command_line_offers_the_registered_laws_and_their_options():
    import argparse

    from vleo.commands.dsmc import add_wall_options

    p = argparse.ArgumentParser()
    add_wall_options(p)
    acts = {a.dest: a for a in p._actions}
    assert list(acts["wall_model"].choices) == list(WALL_MODELS)
    for law in LAWS:
        for q in law.parameters:
            assert q.option in acts[q.name].option_strings


def test_panel_model_maps_the_deprecated_piclas_name_to_maxwell():
    atm = Atmosphere.paper_350km()
    box = trimesh.creation.box([0.3, 0.2, 0.1])
    s = WALL_LAWS["maxwell"].surface_type(0.8, 0.9)
    a = panel_loads(box, atm, s, 10.0, model="piclas")
    b = panel_loads(box, atm, s, 10.0, model="maxwell")
    assert a.model == "maxwell" and np.array_equal(a.force_N, b.force_N)
