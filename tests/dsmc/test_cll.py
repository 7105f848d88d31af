"""The CLL wall wired into the DSMC (`run_dsmc(..., CllSurface)`), the panel model (`vleo.aero`, model "cll")
and the CLIs (docs/cll.md, "Wiring"): limits, DSMC vs exact panel model on convex bodies, the options."""

import json

import numpy as np
import pytest
import trimesh

from vleo.aero import panel_loads
from vleo.cli import main
from vleo.dsmc import run_dsmc
from vleo.errors import VleoInputError
from vleo.geometry.bodies import MeshResolution
from vleo.geometry.build import reference_body, ring_body
from vleo.physics.atmosphere import Atmosphere
from vleo.walls import CllSurface, Surface, make_surface

N = 1_000_000


@pytest.fixture(scope="module")
def atm():
    return Atmosphere.paper_350km()


@pytest.fixture(scope="module")
def cylinder():
    return reference_body(resolution=MeshResolution(n_around=64))[0]


@pytest.fixture(scope="module")
def box():
    return trimesh.creation.box([0.3, 0.2, 0.1])


def _z(a, b, sa, sb=0.0):
    return abs(a - b) / np.hypot(sa, sb)


def test_cll_diffuse_limit_equals_maxwell_diffuse_dsmc(cylinder, atm):
    """alpha_n = sigma_t = 1 is the diffuse wall at T_w: DSMC drag and lift equal the Maxwell wall's at
    g = alpha_T = 1 (same law, different random numbers) within 4 sigma."""
    cll = run_dsmc(cylinder, atm, CllSurface(1.0, 1.0), N, seed=5, aoa_deg=10.0, threads=2)
    mxw = run_dsmc(cylinder, atm, Surface(1.0, 1.0), N, seed=6, aoa_deg=10.0, threads=2)
    assert _z(cll.drag_N, mxw.drag_N, cll.drag_stderr_N, mxw.drag_stderr_N) < 4.0
    assert _z(cll.lift_N, mxw.lift_N, cll.lift_stderr_N, mxw.lift_stderr_N) < 4.0
    assert cll.heat_W == pytest.approx(mxw.heat_W, rel=0.01)  # heat: same law (no batch error bar is kept)


@pytest.mark.parametrize("aoa, beta", [(0.0, 0.0), (25.0, 0.0), (13.0, 7.0)])
def test_cll_diffuse_limit_equals_piclas_panel(box, atm, aoa, beta):
    """Panel model: CLL (1, 1) vs the exact PICLas wall at g = alpha_T = 1, to 1e-9 of |F|."""
    a = panel_loads(box, atm, CllSurface(1.0, 1.0), aoa, beta, model="cll")
    b = panel_loads(box, atm, Surface(1.0, 1.0), aoa, beta, model="maxwell")
    scale = np.linalg.norm(b.force_N)
    assert np.max(np.abs(a.force_N - b.force_N)) < 1e-9 * scale
    assert np.max(np.abs(a.moment_Nm - b.moment_Nm)) < 1e-9 * scale * 0.3
    assert np.max(np.abs(a.panel_force_N - b.panel_force_N)) < 1e-9 * scale


def test_cll_specular_limit_conserves_speed_on_ring(atm):
    """alpha_n = sigma_t = 0 is specular: every wall hit keeps the speed to 1e-12, through the multiple
    reflections inside a ring, and equals the Maxwell wall at g = 0 in the mean."""
    ring = ring_body(2, resolution=MeshResolution(n_around=64))[0]
    res = run_dsmc(ring, atm, CllSurface(0.0, 0.0), 200_000, seed=3, threads=2, batches=16)
    assert res.hits["multiple_reflection_fraction"] > 0.01
    assert res.max_rel_speed_change <= 1e-12
    d = res.to_dict()
    assert d["speed_conservation"]["expected_exact"] is True
    assert abs(res.heat_W) < 1e-9 * res.drag_N * 7.5e3
    spec = run_dsmc(ring, atm, Surface(1.0, 0.0), 200_000, seed=4, threads=2, batches=16)
    assert _z(res.drag_N, spec.drag_N, res.drag_stderr_N, spec.drag_stderr_N) < 4.0


CASES = [  # body, aoa, (alpha_n, sigma_t)
    ("cylinder", 0.0, (0.6, 0.8)),
    ("cylinder", 0.0, (0.2, 0.4)),
    ("box", 25.0, (0.6, 0.8)),
    ("box", 25.0, (0.2, 0.4)),
]


@pytest.mark.parametrize("name, aoa, coeffs", CASES, ids=[f"{c[0]}-{c[2][0]}-{c[2][1]}" for c in CASES])
def test_cll_dsmc_matches_exact_panel_model_on_convex_bodies(request, atm, name, aoa, coeffs):
    """DSMC with the CLL wall vs `vleo.aero` model "cll" (vleo.physics.cll) on the same convex mesh:
    drag and lift within 3 standard errors (1e6 particles)."""
    mesh = request.getfixturevalue(name)
    surface = CllSurface(*coeffs)
    res = run_dsmc(mesh, atm, surface, N, seed=17, aoa_deg=aoa, threads=2)
    ref = panel_loads(mesh, atm, surface, aoa, model="cll")
    assert res.drag_stderr_N < 2e-3 * res.drag_N
    assert _z(res.drag_N, ref.drag_N, res.drag_stderr_N) < 3.0, (res.drag_N, ref.drag_N, res.drag_stderr_N)
    assert _z(res.lift_N, ref.lift_N, res.lift_stderr_N) < 3.0, (res.lift_N, ref.lift_N, res.lift_stderr_N)
    assert res.to_dict()["wall_model"] == "cll"


def test_run_dsmc_wall_arguments(box, atm):
    a = run_dsmc(box, atm, CllSurface(0.5, 0.7), 20_000, seed=1, threads=1, batches=4)
    b = run_dsmc(box, atm, None, 20_000, seed=1, threads=1, batches=4, wall_model="cll", alpha_n=0.5, sigma_t=0.7)
    assert a.drag_N == b.drag_N
    d = a.to_dict()
    assert (d["wall_model"], d["alpha_n"], d["sigma_t"], d["alpha_t"], d["g"]) == ("cll", 0.5, 0.7, None, None)
    m = run_dsmc(box, atm, Surface(0.9, 0.8), 20_000, seed=1, threads=1, batches=4).to_dict()
    assert (m["wall_model"], m["alpha_n"], m["sigma_t"], m["alpha_t"], m["g"]) == ("maxwell", None, None, 0.9, 0.8)
    for kw in ({"wall_model": "cll", "alpha_n": 0.5}, {"wall_model": "cll", "alpha_n": 1.5, "sigma_t": 0.5},
               {"wall_model": "specular"}, {"wall_model": "maxwell", "alpha_n": 0.5}):
        with pytest.raises(VleoInputError):
            run_dsmc(box, atm, None, 20_000, **kw)
    with pytest.raises(VleoInputError, match="Maxwell Surface"):
        run_dsmc(box, atm, Surface(1, 1), 20_000, wall_model="cll", alpha_n=0.5, sigma_t=0.5)
    from vleo.dsmc.trace import trace_chunk

    assert len(trace_chunk.signatures) == 1  # both walls run one compiled kernel (same record field types)


def test_cll_surface_and_make_surface():
    assert CllSurface(0.3, 0.4).model == "cll" and Surface(0.3, 0.4).model == "maxwell"
    assert Surface(0.3, 0.4) == Surface(alpha_t=0.3, g=0.4)  # positional fields unchanged
    for bad in ((1.1, 0.5), (0.5, -0.1), (np.nan, 0.5)):
        with pytest.raises(VleoInputError):
            CllSurface(*bad)
    assert make_surface("cll", alpha_n=0.2, sigma_t=0.3) == CllSurface(0.2, 0.3)
    with pytest.raises(VleoInputError, match="--g 0.5 belongs"):
        make_surface("cll", g=0.5, alpha_n=0.2, sigma_t=0.3, names={"g": "--g"})


def test_dsmc_and_aero_cli_with_cll(tmp_path, box):
    box.export(tmp_path / "box.stl")
    out = tmp_path / "r.json"
    rc = main(["dsmc", str(tmp_path / "box.stl"), "--wall-model", "cll", "--alpha-n", "0.6", "--sigma-t", "0.8",
               "--particles", "40000", "--seed", "1", "--threads", "1", "--no-progress", "--out", str(out)])
    assert rc == 0
    r = json.loads(out.read_text())
    assert (r["wall_model"], r["alpha_n"], r["sigma_t"], r["alpha_t"], r["g"]) == ("cll", 0.6, 0.8, None, None)
    db = tmp_path / "db.csv"
    rc = main(["aero", str(tmp_path / "box.stl"), "--wall-model", "cll", "--alpha-n", "0.6", "--sigma-t", "0.8",
               "--aoa", "0,25", "--out", str(db)])
    assert rc == 0
    meta = json.loads(db.with_suffix(".json").read_text())
    assert meta["model"] == "cll" and meta["alpha_n"] == 0.6 and meta["alpha_t"] is None
    import pandas as pd

    df = pd.read_csv(db)
    ref = panel_loads(box, Atmosphere.paper_350km(), CllSurface(0.6, 0.8), 25.0, model="cll")
    assert df["drag_N"].iloc[1] == pytest.approx(ref.drag_N, rel=1e-9)
    for argv in (["--wall-model", "cll", "--alpha-n", "0.6"], ["--alpha-t", "1", "--g", "1", "--model", "cll"],
                 ["--wall-model", "cll", "--alpha-n", "0.6", "--sigma-t", "0.8", "--model", "piclas"],
                 ["--alpha-t", "1", "--g", "1", "--sigma-t", "0.3"]):
        assert main(["aero", str(tmp_path / "box.stl"), *argv, "--out", str(tmp_path / "bad.csv")]) == 2
        assert not (tmp_path / "bad.csv").exists()
