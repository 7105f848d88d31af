"""Variance reduction of the DSMC (`run_dsmc(..., variance_reduction=...)`, vleo.dsmc.variance, docs/dsmc.md
*Variance reduction*): the wall's conditional mean, the strata, unbiasedness against the exact panel model
on convex bodies (k = 4 standard errors), VR on vs off on a ring, determinism and bad input."""

import numpy as np
import pytest
import trimesh
from numba import njit

from vleo.aero import panel_loads
from vleo.dsmc import run_dsmc
from vleo.dsmc.injection import InjectionBox, face_fluxes
from vleo.dsmc.variance import face_cells, parse_techniques, whole_faces
from vleo.errors import VleoInputError
from vleo.geometry.bodies import MeshResolution
from vleo.geometry.build import reference_body, ring_body
from vleo.physics.atmosphere import Atmosphere
from vleo.rng import stream_key
from vleo.walls import CllSurface, Surface
from vleo.walls.maxwell_flux import reemission_speed
from vleo.walls.maxwell_kernel import expected_reflection, mean_diffuse_speed, reflect

K_SIGMA = 4.0  # every statistical assertion: within 4 standard errors (two-sided p ~ 6e-5 per check)
VR = "wall,strata"


@pytest.fixture(scope="module")
def atm():
    return Atmosphere.paper_350km()


def _z(a, b, sa, sb=0.0):
    return abs(a - b) / np.hypot(sa, sb)


@pytest.mark.parametrize("alpha_t", [0.0, 0.2, 0.65, 0.95, 1.0])
def test_mean_diffuse_speed_equals_closed_form_of_aero(alpha_t):
    """The kernel's E|v_out| (libm erfc below r = 25, asymptotic series above) equals vleo.aero's
    scipy-erfcx closed form to 1e-12 over v/c_w from 0 to 60 (both branches)."""
    cw = 558.0
    v = np.linspace(0.0, 60.0, 601) * cw
    ours = np.array([mean_diffuse_speed(x * x, alpha_t, cw) for x in v])
    ref = cw * reemission_speed((v / cw) ** 2, alpha_t, 1.0)
    assert np.allclose(ours, ref, rtol=1e-12, atol=1e-12 * cw)


@njit(cache=False)
def _sample_reflections(v, n, g, alpha_t, cw, count, seed):
    out = np.zeros((count, 4))
    for i in range(count):
        state = stream_key(seed, i)
        rx, ry, rz, state = reflect(v[0], v[1], v[2], n[0], n[1], n[2], g, alpha_t, cw, state)
        out[i] = rx, ry, rz, rx * rx + ry * ry + rz * rz
    return out


@pytest.mark.parametrize("g, alpha_t", [(1.0, 1.0), (0.95, 0.95), (0.2, 0.2), (0.5, 0.0), (1.0, 0.3)])
def test_expected_reflection_is_the_mean_of_reflect(g, alpha_t):
    """E[v_out | v_in, n] and E|v_out|^2 of `expected_reflection` against 2e5 draws of `reflect` (a grazing
    hit on a tilted wall): every component within 4 standard errors of the sample mean."""
    n = np.array([0.3, -0.5, 0.8])
    n /= np.linalg.norm(n)
    v = np.array([7600.0, 900.0, -2400.0])
    assert v @ n < 0
    cw = 558.0
    s = _sample_reflections(v, n, g, alpha_t, cw, 200_000, 42)
    mean, err = s.mean(axis=0), s.std(axis=0) / np.sqrt(len(s))
    exp = np.array(expected_reflection(v[0], v[1], v[2], v @ v, n[0], n[1], n[2], g, alpha_t, cw))
    for k in range(4):
        if err[k] == 0.0:
            assert exp[k] == pytest.approx(mean[k], rel=1e-12)
        else:
            assert _z(mean[k], exp[k], err[k]) < K_SIGMA, (k, mean[k], exp[k], err[k])


def test_parse_techniques():
    assert parse_techniques(None) == () == parse_techniques("none") == parse_techniques("")
    assert parse_techniques("strata, wall") == ("wall", "strata") == parse_techniques(["wall", "strata", "wall"])
    with pytest.raises(VleoInputError, match="'fast'"):
        parse_techniques("wall,fast")


def test_face_cells_tile_the_faces(atm):
    """The strata of a face carry its flux and tile it: cell fluxes sum to the face's, cell areas to its
    area, every cell on the face plane."""
    box = InjectionBox(np.array([-0.1, -0.2, -0.3]), np.array([0.4, 0.2, 0.3]))
    flux = face_fluxes(box, np.array([7700.0, 300.0, 0.0]), atm.number_densities, atm.thermal_speeds)
    cells = face_cells(flux, box, 3)
    whole = whole_faces(flux, box)
    assert len(cells) == 9 * len(whole)
    for k, f, fl in zip(whole.species, whole.face, whole.flux):
        sel = (cells.species == k) & (cells.face == f)
        assert cells.flux[sel].sum() == pytest.approx(fl, rel=1e-13)
        axis = f // 2
        ext = cells.hi[sel] - cells.lo[sel]
        assert np.all(ext[:, axis] == box.hi[axis] - box.lo[axis])  # the box's extent: starts on its face
        area = np.prod(np.delete(ext, axis, axis=1), axis=1).sum()
        assert area == pytest.approx(box.face_area(f), rel=1e-12)


CONVEX = {
    "plate": (lambda: trimesh.creation.box([0.01, 0.3, 0.2]), 30.0),  # a thin flat plate at 30 deg
    "sphere": (lambda: trimesh.creation.icosphere(subdivisions=3, radius=0.1), 0.0),
    "cylinder": (lambda: reference_body(resolution=MeshResolution(n_around=48))[0], 5.0),
}
SURFACES = [(0.0, 0.0), (1.0, 1.0), (0.95, 0.95), (0.2, 0.2)]


@pytest.mark.parametrize("surf", SURFACES, ids=[f"at{a}_g{g}" for a, g in SURFACES])
@pytest.mark.parametrize("body", list(CONVEX))
def test_variance_reduced_dsmc_matches_exact_panel_model(atm, body, surf):
    """On convex bodies the exact PICLas panel model (vleo.aero, model "piclas", same mesh) is the
    expectation of the DSMC: with both techniques on, drag and lift within 4 standard errors."""
    make, aoa = CONVEX[body]
    mesh = make()
    surface = Surface(*surf)
    res = run_dsmc(mesh, atm, surface, 200_000, seed=21, aoa_deg=aoa, threads=1, batches=16,
                   variance_reduction=VR)
    ref = panel_loads(mesh, atm, surface, aoa, model="maxwell")
    assert res.to_dict()["variance_reduction"]["techniques"] == ["wall", "strata"]
    assert res.drag_stderr_N < 0.01 * res.drag_N
    assert _z(res.drag_N, ref.drag_N, res.drag_stderr_N) < K_SIGMA, (res.drag_N, ref.drag_N, res.drag_stderr_N)
    if aoa:
        assert _z(res.lift_N, ref.lift_N, res.lift_stderr_N) < K_SIGMA, (res.lift_N, ref.lift_N)


@pytest.fixture(scope="module")
def ring():
    return ring_body(2, resolution=MeshResolution(n_around=48))[0]


@pytest.mark.parametrize("s", [0.0, 0.2, 0.95])
def test_ring_variance_reduction_agrees_with_plain_estimator(atm, ring, s):
    """Ring (2) with multiple reflections (no exact reference): VR on and off (independent seeds) agree in
    drag within 4 combined standard errors, at g = alpha_T = 0 (specular), 0.2 and 0.95."""
    n = 200_000
    on = run_dsmc(ring, atm, Surface(s, s), n, seed=31, threads=1, batches=16, variance_reduction=VR)
    off = run_dsmc(ring, atm, Surface(s, s), n, seed=32, threads=1, batches=16)
    assert on.leaked_particles == 0 and on.lost_particles == 0
    assert _z(on.drag_N, off.drag_N, on.drag_stderr_N, off.drag_stderr_N) < K_SIGMA, (on.drag_N, off.drag_N)


def test_variance_reduction_same_numbers_on_1_and_2_threads(atm, ring):
    a = run_dsmc(ring, atm, Surface(0.2, 0.2), 100_000, seed=3, threads=1, batches=16, variance_reduction=VR)
    b = run_dsmc(ring, atm, Surface(0.2, 0.2), 100_000, seed=3, threads=2, batches=16, variance_reduction=VR)
    assert a.to_dict()["variance_reduction"]["strata"] > 0  # the pilot and the strata ran
    assert np.array_equal(a.batch_drag_N, b.batch_drag_N) and a.heat_W == b.heat_W
    assert np.array_equal(a.surface.force, b.surface.force)


def test_variance_reduction_bad_input(atm):
    box = trimesh.creation.box([0.3, 0.2, 0.1])
    with pytest.raises(VleoInputError, match="Maxwell"):
        run_dsmc(box, atm, CllSurface(0.5, 0.5), 20_000, variance_reduction="wall")
    with pytest.raises(VleoInputError, match="unknown technique"):
        run_dsmc(box, atm, Surface(1, 1), 20_000, variance_reduction="antithetic")
    # too few particles for a pilot: the run goes on without strata and says so
    res = run_dsmc(box, atm, Surface(1, 1), 2_000, batches=4, threads=1, variance_reduction="strata")
    assert "not used" in res.to_dict()["variance_reduction"]["strata"]


def test_cli_variance_reduction(tmp_path):
    """`vleo dsmc --variance-reduction wall,strata` runs both and says so in the JSON (new key, old keys kept)."""
    import json

    from vleo.cli import main

    trimesh.creation.box([0.3, 0.2, 0.1]).export(tmp_path / "box.stl")
    argv = ["dsmc", str(tmp_path / "box.stl"), "--alpha-t", "0.9", "--g", "0.9", "--particles", "100000", "--seed",
            "2", "--batches", "8", "--threads", "1", "--no-progress"]
    assert main(argv + ["--variance-reduction", "wall,strata", "--out", str(tmp_path / "vr.json")]) == 0
    assert main(argv + ["--out", str(tmp_path / "plain.json")]) == 0
    vr, plain = (json.loads((tmp_path / f"{n}.json").read_text()) for n in ("vr", "plain"))
    assert vr["variance_reduction"]["techniques"] == ["wall", "strata"] and vr["variance_reduction"]["strata"] > 0
    assert plain["variance_reduction"] == {"techniques": []}
    assert list(plain) == list(vr)  # the same keys in the same order, with or without the techniques
    assert _z(vr["drag_N"], plain["drag_N"], vr["drag_stderr_N"], plain["drag_stderr_N"]) < K_SIGMA
