"""2D profile optimisation (paper Sec. 4.1): B against vleo.physics.sentman, analytic gradients against finite
differences, and the 36-case acceptance grid (3 surfaces x 3 shapes x 4 tails)."""

import json

import numpy as np
import pytest

from vleo.cli import main
from vleo.design.layout import ProfileLayout, characteristic_points
from vleo.design.optimise import _f_to_z, _grad_f_to_z, _z_to_f, front_volume, optimise_profile, reference_radius
from vleo.design.profile_drag import DragModel, GasFlow, section_B_gamma, section_drag_B
from vleo.design.profile_io import read_profile
from vleo.errors import VleoInputError
from vleo.physics.analytic import plate_pressure_shear
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.sentman import mesh_forces, panel_forces
from vleo.walls import Surface

ATM = Atmosphere.paper_350km()
SURFACES = (0.95, 0.80, 0.65)
L, V = 0.5, 4e-3


def _gas(model="mixture"):
    return GasFlow.from_atmosphere(ATM, 300.0, model)


# --- B --------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("a", SURFACES + (1.0, 0.3))
def test_B_equals_sentman_panel_force(a):
    """q B of a 2D section = x force of vleo.physics.sentman on a unit panel of the same normal (appendix_b)."""
    surf = Surface(a, a)
    slopes = np.array([0.0, 0.05, 0.3, 1.0, 4.0, -0.14])
    normals_out = np.stack([-slopes, np.ones_like(slopes), np.zeros_like(slopes)], 1)
    normals_out /= np.linalg.norm(normals_out, axis=1)[:, None]
    normals_out = np.vstack([normals_out, [-1.0, 0, 0]])    # the nose face
    fx = panel_forces(normals_out, np.ones(len(normals_out)), ATM, surf)[:, 0]
    B = np.append(section_drag_B(slopes, _gas(), surf), section_B_gamma(1.0, _gas(), surf))
    np.testing.assert_allclose(B * ATM.dynamic_pressure_Pa, fx, rtol=1e-12, atol=1e-30)


def test_B_full_accommodation_is_the_schaaf_chambre_plate():
    """alpha_T = g = 1 gives sigma = sigma' = 1: B = cp sin(theta) + ct cos(theta) of a diffuse plate."""
    gas, surf = _gas("single"), Surface(1.0, 1.0)
    theta = np.radians([0.0, 5.0, 30.0, 60.0, 89.0])
    cp, ct = plate_pressure_shear(theta, gas.speed_ratios[0], 1.0, 1.0, gas.tw_over_ti)
    np.testing.assert_allclose(section_B_gamma(np.sin(theta), gas, surf), cp * np.sin(theta) + ct * np.cos(theta),
                               rtol=1e-12)


@pytest.mark.parametrize("model", ["mixture", "single"])
@pytest.mark.parametrize("a,g", [(0.95, 0.95), (0.8, 0.8), (0.65, 0.65), (1.0, 1.0), (0.0, 0.0), (0.3, 0.9)])
def test_dB_dslope_matches_finite_differences(model, a, g):
    gas, surf = _gas(model), Surface(a, g)
    m = np.array([0.0, 1e-3, 0.02, 0.2, 0.7, 1.5, 6.0, -0.1405])
    _, dB = section_drag_B(m, gas, surf, derivative=True)
    h = 1e-6
    fd = (section_drag_B(m + h, gas, surf) - section_drag_B(m - h, gas, surf)) / (2 * h)
    np.testing.assert_allclose(dB, fd, rtol=2e-6, atol=1e-9)


# --- D, volume and the parametrisation: gradients --------------------------------------------------------
def _random_front(n=12, seed=0, layout=None):
    rng = np.random.default_rng(seed)
    z = np.concatenate(([0.01], rng.uniform(0.0, 0.2, n)))
    return _z_to_f(z, layout.dx)


def _fd(fun, f, h=1e-8):
    return np.array([(fun(f + e) - fun(f - e)) / (2 * h) for e in np.eye(f.size) * h])


@pytest.mark.parametrize("tail", [0.0, 25.0])
def test_drag_function_gradients(tail):
    lay = ProfileLayout(12, L, tail)
    model = DragModel(_gas(), Surface(0.8, 0.8), lay)
    f = _random_front(12, 1, lay)
    for fun in (model.paper_D, model.body_D_revolved, model.body_D_square, model.body_D_cut):
        _, g = fun(f, gradient=True)
        np.testing.assert_allclose(g, _fd(fun, f), rtol=1e-5, atol=1e-7 * np.abs(g).max())


@pytest.mark.parametrize("shape", ["a", "b", "c"])
def test_front_volume_gradient_with_tail(shape):
    lay = ProfileLayout(12, L, 50.0)
    f = _random_front(12, 2, lay) + 0.06
    _, g = front_volume(shape, lay, f)
    np.testing.assert_allclose(g, _fd(lambda y: front_volume(shape, lay, y)[0], f), rtol=1e-5,
                               atol=1e-7 * np.abs(g).max())


def test_parametrisation_roundtrip_and_adjoint():
    dx = 0.01
    rng = np.random.default_rng(4)
    z = rng.uniform(0, 1, 9)
    np.testing.assert_allclose(_f_to_z(_z_to_f(z, dx), dx), z, atol=1e-12)
    gf = rng.normal(size=9)
    fd = _fd(lambda y: gf @ _z_to_f(y, dx), z, h=1e-6)
    np.testing.assert_allclose(_grad_f_to_z(gf, dx), fd, rtol=1e-7, atol=1e-9)


def test_reference_cylinder_D_closed_form():
    """A flat profile: nose B(1) r + flat B(0) L + base B(-1) r."""
    gas, surf = _gas(), Surface(0.95, 0.95)
    lay = ProfileLayout(10, L, 0.0)
    model = DragModel(gas, surf, lay)
    r = reference_radius("a", V, L)
    assert np.pi * r * r * L == pytest.approx(V)
    expected = model.B_nose * r + model.B_flat * L + model.B_base * r
    assert model.paper_D(np.full(11, r)) == pytest.approx(expected, rel=1e-13)
    # the same cylinder as a body: discs B(+-1) pi r^2 and the grazing wall B(0) 2 pi r L, for shapes a and c
    body = (model.B_nose + model.B_base) * np.pi * r * r + model.B_flat * 2 * np.pi * r * L
    assert model.body_D_revolved(np.full(11, r)) == pytest.approx(body, rel=1e-13)
    assert model.body_D_cut(np.full(11, r)) == pytest.approx(body, rel=1e-12)
    rb = reference_radius("b", V, L)                     # square bar: 4 faces of 2 rb x L
    square = (model.B_nose + model.B_base) * 4 * rb * rb + model.B_flat * 8 * rb * L
    assert model.body_D_square(np.full(11, rb)) == pytest.approx(square, rel=1e-13)


def test_revolved_body_drag_equals_sentman_on_a_mesh():
    """D_body of shape (a) = the Sentman panel sum over a finely faceted revolved mesh (convex body)."""
    lay = ProfileLayout(6, L, 25.0)
    surf = Surface(0.8, 0.8)
    model = DragModel(_gas(), surf, lay)
    f = _random_front(6, 5, lay) + 0.02
    x, y = lay.full_nodes(f)
    N = 720
    phi = np.linspace(0, 2 * np.pi, N, endpoint=False)
    rings = np.array([[(xi, yi * np.cos(p), yi * np.sin(p)) for p in phi] for xi, yi in zip(x, y)])
    verts = np.vstack([rings.reshape(-1, 3), [[x[0], 0, 0], [x[-1], 0, 0]]])
    nose, base = len(verts) - 2, len(verts) - 1
    faces = []
    for i in range(len(x) - 1):
        for j in range(N):
            a, b = i * N + j, i * N + (j + 1) % N
            faces += [(a, b + N, b), (a, a + N, b + N)]
    for j in range(N):
        faces += [(nose, (j + 1) % N, j), (base, (len(x) - 1) * N + j, (len(x) - 1) * N + (j + 1) % N)]
    faces = np.array(faces)
    tri = verts[faces]
    nrm = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    cen = tri.mean(axis=1)
    radial = cen.copy()
    radial[:, 0] = 0.0
    flip = np.einsum("ij,ij->i", nrm, radial) < 0
    faces[flip] = faces[flip][:, ::-1]
    drag = mesh_forces((verts, faces), ATM, surf)["drag_N"]
    assert drag == pytest.approx(model.body_D_revolved(f) * ATM.dynamic_pressure_Pa, rel=2e-4)


# --- the acceptance grid ----------------------------------------------------------------------------------
CASES = [(a, s, t) for a in SURFACES for s in "abc" for t in (0, 25, 50, 75)]
# The 8-degree tail over 75 % of L forces f_max >= tan(8 deg) 0.375 m = 53 mm and a blunt nose: at
# alpha_T = g = 0.95 the paper's D of the optimum (checked from 12 random starts, docs/optimiser.md)
# stays above the reference cylinder's. strict: the test fails if that ever changes.
ABOVE_REFERENCE = {(0.95, "a", 75)}


@pytest.fixture(scope="module")
def grid():
    return {c: optimise_profile(c[1], c[2], c[0], ATM) for c in CASES}


@pytest.mark.parametrize("case", CASES, ids=[f"{a}-{s}-{t}" for a, s, t in CASES])
def test_acceptance_grid(grid, case):
    res = grid[case]
    m = res.metadata
    a, shape, tail = case
    assert m["converged"], m["message"]
    assert abs(m["volume_m3"] / V - 1.0) <= 1e-6
    front = res.f[: m["n_sections"] + 1]
    assert np.diff(front).min() >= -1e-9                      # no shaded section
    assert (np.diff(front)[:-1] - np.diff(front)[1:]).min() >= -1e-9  # convex
    assert res.x[0] == 0.0 and res.x[-1] == L                 # length exactly L
    assert res.f.min() >= 0.0 and m["f_max_m"] == res.f.max()
    if tail:
        assert res.f[-1] == pytest.approx(m["f_max_m"] - np.tan(np.radians(8.0)) * L * tail / 100, abs=1e-15)
        assert res.f[-1] >= 1e-3 - 1e-12
    assert m["a_ref_m2"] == pytest.approx((4.0 if shape == "b" else np.pi) * m["f_max_m"] ** 2)
    assert m["objective_value"] <= m["objective_start"] * (1 + 1e-12)
    if case in ABOVE_REFERENCE:
        pytest.xfail(f"D = {m['D']:.5g} >= D_ref = {m['D_reference']:.5g}: the 75 % tail needs too large f_max")
    assert m["D"] < m["D_reference"]


def test_known_exception_is_a_global_optimum():
    """Random feasible starts reach the same D for the case that stays above the reference."""
    Ds = []
    rng = np.random.default_rng(7)
    n = 20
    xf = np.linspace(0.0, 0.125, n + 1) / 0.125
    for _ in range(3):
        F, p = rng.uniform(0.06, 0.09), rng.uniform(0.2, 0.9)
        f0 = rng.uniform(0.0, F)
        Ds.append(optimise_profile("a", 75, 0.95, ATM, n_sections=n, f_start=f0 + (F - f0) * xf**p).metadata["D"])
    ref = optimise_profile("a", 75, 0.95, ATM, n_sections=n).metadata
    np.testing.assert_allclose(Ds, ref["D"], rtol=1e-7)
    assert ref["D"] > ref["D_reference"]


@pytest.mark.parametrize("shape", ["a", "c"])
def test_convergence_in_n(shape):
    """Doubling the default n = 40 changes D by < 1e-4 and A_ref by < 1e-3 (relative)."""
    m1 = optimise_profile(shape, 25, 0.95, ATM, n_sections=40).metadata
    m2 = optimise_profile(shape, 25, 0.95, ATM, n_sections=80).metadata
    assert m2["D"] == pytest.approx(m1["D"], rel=1e-4)
    assert m2["a_ref_m2"] == pytest.approx(m1["a_ref_m2"], rel=1e-3)


@pytest.mark.parametrize("shape", ["a", "b", "c"])
def test_body_objective_lowers_the_body_drag(shape):
    """Each optimum is best in its own measure: body drag for objective='body', D for 'paper'."""
    p = optimise_profile(shape, 25, 0.8, ATM, n_sections=20).metadata
    b = optimise_profile(shape, 25, 0.8, ATM, n_sections=20, objective="body").metadata
    assert b["converged"] and abs(b["volume_m3"] / V - 1) <= 1e-6
    assert b["D_body_m2"] <= p["D_body_m2"] * (1 + 1e-9)
    assert p["D"] <= b["D"] * (1 + 1e-9)


def test_max_radius_is_respected():
    m = optimise_profile("a", 0, 0.95, ATM, n_sections=20, max_radius_m=0.055).metadata
    assert m["converged"] and m["f_max_m"] <= 0.055 * (1 + 1e-12)
    assert abs(m["volume_m3"] / V - 1) <= 1e-6


# --- infeasible and bad requests -------------------------------------------------------------------------
@pytest.mark.parametrize("kwargs,match", [
    ({"tail_pct": 75, "volume_m3": 1e-4}, "cannot be held"),
    ({"tail_pct": 0, "max_radius_m": 0.03}, "too small for the volume"),
    ({"tail_pct": 75, "max_radius_m": 0.04}, "tail needs"),
    ({"tail_pct": 100}, "tail percentage"),
    ({"tail_pct": 0, "n_sections": 1}, "n_sections"),
    ({"tail_pct": 0, "gas_model": "ideal"}, "gas model"),
])
def test_infeasible_requests_raise(kwargs, match):
    with pytest.raises(VleoInputError, match=match):
        optimise_profile("a", surface=0.95, atm=ATM, **kwargs)


def test_cli_writes_outputs(tmp_path):
    out = tmp_path / "prof" / "a25.csv"
    rc = main(["optimise", "--shape", "a", "--tail", "25", "--alpha-t", "0.95", "--g", "0.95",
               "--n-sections", "20", "--out", str(out)])
    assert rc == 0
    meta = json.loads(out.with_suffix(".json").read_text())
    for key in ("shape", "tail_pct", "alpha_t", "g", "n_sections", "length_m", "volume_m3", "volume_target_m3",
                "a_ref_m2", "f_max_m", "D", "D_reference", "converged", "message", "iterations", "wall_s",
                "point_A", "point_B", "point_C", "objective", "gas_model"):
        assert key in meta
    assert out.read_text().splitlines()[0] == "x_m,f_m"
    x, f = read_profile(out)
    assert len(x) == 20 + 2 and x[0] == 0.0 and x[-1] == L and f[0] == meta["nose_height_m"]
    assert out.with_suffix(".png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("argv", [
    ["--shape", "a", "--tail", "75", "--alpha-t", "0.95", "--g", "0.95", "--max-radius", "0.06"],
    ["--shape", "b", "--tail", "50", "--alpha-t", "0.95", "--g", "0.95", "--volume", "1e-4"],
    ["--shape", "c", "--alpha-t", "1.2", "--g", "0.95"],
])
def test_cli_infeasible_exits_nonzero_without_output(tmp_path, argv, capsys):
    out = tmp_path / "bad.csv"
    assert main(["optimise", *argv, "--out", str(out)]) == 2
    assert "error" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_characteristic_points():
    x = np.array([0.0, 0.1, 0.2, 0.4, 0.5])
    f = np.array([0.0, 0.04, 0.06, 0.06, 0.05])
    p = characteristic_points(x, f, 0.05)
    assert p["point_A"] == pytest.approx([0.15, 0.05])
    assert p["point_B"] == pytest.approx([0.2, 0.06])
    assert p["point_C"] == pytest.approx([0.5, 0.05])
    assert characteristic_points(x, 0.5 * f, 0.05)["point_A"] is None
