"""The decay's drag model from the exact panel model of the DSMC's wall (vleo.orbit.aero_drag)."""
import json

import numpy as np
import pytest

from vleo.aero import panel_loads
from vleo.geometry.bodies import MeshResolution
from vleo.geometry.build import reference_body, ring_body
from vleo.orbit import msis
from vleo.orbit.aero_drag import AeroPanel, dsmc_scaled_aero
from vleo.orbit.drag import Scaled, SentmanMesh
from vleo.orbit.solar import parse_date, scenario
from vleo.orbit.table import load_body
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.constants import MU_EARTH, R_EARTH
from vleo.walls import Surface

ATM = Atmosphere.paper_350km()
WALL = Surface(0.95, 0.95, 300.0)


@pytest.fixture(scope="module")
def cylinder():
    return reference_body()[0]


@pytest.fixture(scope="module")
def model(cylinder):
    return AeroPanel(cylinder, WALL)


def _msis_atmospheres():
    """Orbit-mean NRLMSISE-00 free streams 100-1000 km, three activities, inertial and co-rotating speeds."""
    out = []
    h = np.array([100.0, 120, 160, 200, 280, 350, 420, 500, 700, 1000])
    for sc in ("low", "moderate", "high"):
        _, n, temp, *_ = msis.orbit_mean(np.array([parse_date("2025-03-01")]), h, scenario(sc), 51.6,
                                         msis.DEFAULT_GRID.samples)
        for i, hh in enumerate(h):
            v = np.sqrt(MU_EARTH / (R_EARTH + hh * 1e3))
            for f in (1.0, 0.94):
                dens = dict(zip(msis.SPECIES, map(float, n[0, i]), strict=True))
                out.append(Atmosphere(float(temp[0, i]), float(v * f), dens))
    return out


def test_exact_is_panel_loads(model, cylinder):
    direct = panel_loads(cylinder, ATM, WALL).drag_N / ATM.dynamic_pressure_Pa
    assert model.cda_m2_exact(ATM) == pytest.approx(direct, rel=1e-12)
    assert model.convex


def test_drag_of_a_table_is_the_sum_over_the_tables_own_interpolation(model):
    # _drag reuses one stencil over a body's incidences for all its node tables: the same numbers, bit for bit,
    # as interpolating each table afresh (WallTable.evaluate), on the study's grid and on a coarser one
    from vleo.walls.maxwell_table import wall_table

    for n_grid in (None, 65):
        tab = wall_table(ATM, WALL) if n_grid is None else wall_table(ATM, WALL, n_grid=n_grid)
        p, tau, _ = tab.evaluate(model._gamma)
        g = model._gamma
        assert model._drag(tab) == float(np.sum(model._area * (p * g + tau * (1.0 - g * g))))


def test_interpolation_against_exact_on_msis(model):
    atms = _msis_atmospheres()
    fast = model.cda_m2_many(atms)
    exact = np.array([model.cda_m2_exact(a) for a in atms])
    # measured 6.6e-5 (the H-rich 1000 km nodes), 7e-6 at the paper's free stream; the decay's MSIS grid
    # alone moves a lifetime by 6.5e-4
    assert np.max(np.abs(fast / exact - 1.0)) < 1.5e-4
    assert model.cda_m2(ATM) == pytest.approx(model.cda_m2_exact(ATM), rel=2e-5)
    assert fast[0] != fast[-1]  # follows the composition


def test_full_accommodation_is_the_sentman_mix(cylinder):
    # the PICLas wall at alpha_T = 1 is Sentman's diffuse + specular wall (docs/aero.md)
    wall = Surface(1.0, 0.7, 300.0)
    aero = AeroPanel(cylinder, wall)
    atm = _msis_atmospheres()[7]
    assert aero.cda_m2_exact(atm) == pytest.approx(SentmanMesh(cylinder, wall).cda_m2(atm), rel=1e-9)


def test_convex_body_matches_dsmc_at_study_atmosphere(model, cylinder):
    from vleo.dsmc import run_dsmc

    sim = run_dsmc(cylinder, ATM, WALL, 200_000, seed=11, threads=1)
    delta = (sim.cda_m2 - model.cda_m2(ATM)) / sim.cda_stderr_m2
    assert abs(delta) < 4.0, (sim.cda_m2, sim.cda_stderr_m2, model.cda_m2(ATM))


def test_scaled_model_reproduces_dsmc_exactly(model, cylinder):
    dsmc_cda = 1.0123 * model.cda_m2(ATM)
    scaled = dsmc_scaled_aero(cylinder, WALL, dsmc_cda, ATM, panel=model)
    assert isinstance(scaled, Scaled) and scaled.factor == pytest.approx(1.0123, rel=1e-12)
    assert scaled.cda_m2(ATM) == pytest.approx(dsmc_cda, rel=1e-13)
    atm = _msis_atmospheres()[4]
    assert scaled.cda_m2_many([atm])[0] == pytest.approx(1.0123 * model.cda_m2(atm), rel=1e-13)


def test_ring_is_shaded_and_scaled(tmp_path):
    mesh = ring_body(2, resolution=MeshResolution(48, 1))[0]
    ring = AeroPanel(mesh, WALL)
    assert not ring.convex
    direct = panel_loads(mesh, ATM, WALL, shading="auto").drag_N / ATM.dynamic_pressure_Pa
    assert ring.cda_m2_exact(ATM) == pytest.approx(direct, rel=1e-12)  # same first-hit shading as vleo.aero
    stl = tmp_path / "ring2.stl"
    mesh.export(stl)
    res = tmp_path / "ring2.json"
    res.write_text(json.dumps({"cda_m2": 1.05 * ring.cda_m2(ATM), "alpha_t": 0.95, "g": 0.95}))
    scaled, meta = load_body(res, panel_mesh=stl, reference_atm=ATM)
    assert meta["panel"] == "aero" and meta["scale"] == pytest.approx(1.05, rel=1e-6)
    assert scaled.cda_m2(ATM) == pytest.approx(1.05 * ring.cda_m2(ATM), rel=1e-12)


def test_load_body_default_is_aero_sentman_selectable(tmp_path, cylinder):
    stl = tmp_path / "ref.stl"
    cylinder.export(stl)
    aero, meta = load_body(stl, 0.95, 0.95)
    assert isinstance(aero, AeroPanel) and meta["panel"] == "aero"
    sent, meta = load_body(stl, 0.95, 0.95, panel="sentman")
    assert isinstance(sent, SentmanMesh) and meta["panel"] == "sentman"
    from vleo.errors import VleoInputError

    with pytest.raises(VleoInputError, match="panel model"):
        load_body(stl, 0.95, 0.95, panel="nope")


def test_cli_scaled_panel_at_given_atmosphere(tmp_path, cylinder):
    from vleo.cli import main

    stl = tmp_path / "ref.stl"
    cylinder.export(stl)
    res = tmp_path / "ref.json"
    res.write_text(json.dumps({"cda_m2": 0.0304, "alpha_t": 0.95, "g": 0.95}))
    atm_json = tmp_path / "atm.json"
    atm_json.write_text(json.dumps(ATM.as_table()))
    for panel, tol in (("aero", 0.01), ("sentman", 0.15)):  # the Sentman mix assumes alpha_T = 1
        out = tmp_path / f"{panel}.csv"
        assert main(["decay", "--mass", "4", "--body", str(res), "--panel-mesh", str(stl), "--panel", panel,
                     "--atmosphere", str(atm_json), "--start-km", "250", "--solar", "high", "--out", str(out)]) == 0
        meta = json.loads(out.with_suffix(".json").read_text())["body"]
        assert meta["panel"] == panel and abs(meta["scale"] - 1.0) < tol
    assert main(["decay", "--mass", "4", "--body", str(res), "--panel-mesh", str(stl), "--atmosphere",
                 str(tmp_path / "missing.json"), "--out", str(tmp_path / "x.csv")]) == 2


def test_state_round_trip_through_the_decay_panels_file_is_bit_identical(tmp_path, cylinder):
    """`decay_panels` writes each body's panel state once; the scenario jobs rebuild the model from it. The
    rebuilt model must give the same C_D A in every bit (the decay table is byte-identical either way), on a
    convex body and on a shaded concave one, inside the interpolation box and outside it (exact path)."""
    from vleo.study.decay_lifetimes import panel_key, read_panels, write_panels

    ring = ring_body(2, resolution=MeshResolution(n_around=48))[0]
    stls = []
    for name, mesh in (("reference", cylinder), ("ring2", ring)):
        stls.append(tmp_path / f"{name}.stl")
        mesh.export(stls[-1])
    cases = [("reference", 0.95, 0.95), ("ring2", 0.95, 0.95)]
    assert write_panels(cases, stls, tmp_path / "panels.npz", 300.0) == 2
    panels = read_panels(tmp_path / "panels.npz")
    atms = _msis_atmospheres()
    hot = Atmosphere(2500.0, 7600.0, {"O": 1e15, "N2": 1e14})  # outside the (T, V) box: evaluated exactly
    for (body, a, g), stl in zip(cases, stls, strict=True):
        from vleo.orbit.table import _load_mesh

        direct = AeroPanel(_load_mesh(stl), Surface(a, g, 300.0))
        state, t_w = panels[panel_key(body, a, g)]
        rebuilt = AeroPanel.from_state(state, Surface(a, g, t_w))
        assert t_w == 300.0 and rebuilt.convex == direct.convex == (body == "reference")
        assert np.array_equal(rebuilt.cda_m2_many(atms), direct.cda_m2_many(atms))
        assert rebuilt.cda_m2(hot) == direct.cda_m2(hot)
