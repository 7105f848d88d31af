"""Free-form polytope bodies (vleo.design.freeform, docs/freeform.md): geometry identities, exact derivatives,
special cases, panel-model consistency, the Wulff shape, constraints at the optimum, bad input, the CLI."""

import json

import numpy as np
import pytest

from vleo.aero import panel_loads, wall_table
from vleo.design.freeform import (
    FreeformResult,
    FreeformSpec,
    build_problem,
    cylinder_h,
    drag_per_area,
    optimise_freeform,
)
from vleo.design.freeform_geometry import normal_set, polytope, polytope_mesh, symmetry_groups
from vleo.errors import VleoInputError
from vleo.geometry.convexity import is_convex
from vleo.geometry.mesh_checks import check_closed
from vleo.physics.atmosphere import Atmosphere
from vleo.walls import Surface

ATM = Atmosphere.paper_350km()
WALL = Surface(0.95, 0.95)
FAST = dict(n_polar=3, n_azimuth=8, starts=1)  # small problems: each optimisation takes about a second


def optimise(spec, surface=WALL, **kw):
    """The cylinder start only (the revolved start runs the profile optimiser: tested once, below)."""
    return optimise_freeform(spec, ATM, surface, revolved_start=kw.pop("revolved_start", False), **kw)


def random_body(seed=1, n_polar=4, n_azimuth=12):
    normals, _, _ = normal_set(n_polar, n_azimuth)
    rng = np.random.default_rng(seed)
    return normals, 0.1 + 0.02 * rng.random(len(normals))


# --- geometry -------------------------------------------------------------------------------------------

def test_minkowski_volume_and_closed_mesh():
    normals, h = random_body()
    P = polytope(normals, h)
    # V = (1/3) sum h_k A_k (the origin is inside) and the divergence theorem sum n_k A_k = 0
    assert P.volume_m3 == pytest.approx(np.sum(h * P.areas) / 3.0, rel=1e-12)
    assert np.abs(normals.T @ P.areas).max() < 1e-14
    mesh = check_closed(polytope_mesh(P))
    assert is_convex(mesh)
    assert mesh.volume == pytest.approx(P.volume_m3, rel=1e-12)
    assert mesh.area == pytest.approx(P.areas.sum(), rel=1e-12)
    # every triangle lies on one of the planes and its winding gives that plane's outward normal
    k = np.argmax(mesh.face_normals @ normals.T, axis=1)
    assert np.allclose(np.einsum("ij,ij->i", mesh.face_normals, normals[k]), 1.0, atol=1e-9)
    assert np.abs(np.einsum("ij,ij->i", mesh.triangles_center, normals[k]) - h[k]).max() < 1e-12


def test_exact_derivatives_against_central_differences():
    normals, h = random_body(seed=3)
    P = polytope(normals, h)
    H = P.hessian()
    eps = 1e-7  # central differences: truncation ~eps^2, rounding ~1e-16 * A / eps ~ 1e-11
    worst_a, worst_h = 0.0, 0.0
    for k in range(0, len(h), 7):
        hp, hm = h.copy(), h.copy()
        hp[k] += eps
        hm[k] -= eps
        Pp, Pm = polytope(normals, hp), polytope(normals, hm)
        worst_a = max(worst_a, abs((Pp.volume_m3 - Pm.volume_m3) / (2 * eps) - P.areas[k]))
        worst_h = max(worst_h, np.abs((Pp.areas - Pm.areas) / (2 * eps) - H[:, k]).max())
    assert worst_a < 1e-9 * P.areas.max()
    assert worst_h < 1e-7 * np.abs(H).max()
    # homogeneity (A_k is of degree 2 in h) and translation invariance
    assert np.abs(H @ h - 2 * P.areas).max() < 1e-12 * P.areas.max()
    assert np.abs(H @ (normals @ [0.01, -0.02, 0.03])).max() < 1e-12 * P.areas.max()
    assert np.allclose(H, H.T, atol=1e-15 * np.abs(H).max())


def test_square_box_and_cylinder_are_special_cases():
    spec = FreeformSpec(n_polar=3, n_azimuth=8, symmetry="quad")
    prob = build_problem(spec)
    n = prob.normals
    a, L = 0.09, 0.5
    # the square extrusion (b): side planes at 0, 90, 180, 270 deg at a/2, every other plane touching
    box = np.array([[x, y, z] for x in (0, L) for y in (-a / 2, a / 2) for z in (-a / 2, a / 2)])
    h = np.max(box @ n.T, axis=0)
    P = polytope(n, h)
    assert P.volume_m3 == pytest.approx(a * a * L, rel=1e-12)
    assert np.allclose(np.sort(P.vertices, axis=0), np.sort(box, axis=0), atol=1e-12)
    assert int(P.active.sum()) == 6
    # the box is in the quad-symmetric space: equal h within every symmetry group
    for grp in np.unique(prob.groups):
        assert np.ptp(h[prob.groups == grp]) < 1e-15
    # the reference cylinder of the parametrisation: the prism of V and L
    Pc = polytope(n, cylinder_h(prob, spec))
    assert Pc.volume_m3 == pytest.approx(spec.volume_m3, rel=1e-9)
    assert np.ptp(Pc.vertices[:, 0]) == pytest.approx(L, rel=1e-12)


def test_symmetry_groups():
    n, pol, az = normal_set(3, 8)
    g_axi = symmetry_groups(n, "axisymmetric", 8)
    assert g_axi.max() + 1 == 2 + len(np.unique(pol[2:]))  # one value per ring, plus nose and base
    g_quad = symmetry_groups(n, "quad", 8)
    assert g_quad.max() + 1 == 2 + 5 * 2  # 8 azimuths: {0, 90, 180, 270} and {45, 135, 225, 315}
    assert symmetry_groups(n, "none", 8).max() + 1 == len(n)
    with pytest.raises(VleoInputError, match="n_azimuth"):
        symmetry_groups(*normal_set(3, 6)[:1], "quad", 6)


# --- drag: the panel model's own numbers ----------------------------------------------------------------

@pytest.mark.parametrize("chi_max, beta_max", [(0.0, 0.0), (10.0, 5.0)])
def test_drag_equals_panel_model(chi_max, beta_max):
    normals, h = random_body(seed=5)
    mesh = polytope_mesh(polytope(normals, h))
    chi = np.linspace(0, chi_max, 3) if chi_max else [0.0]
    beta = np.linspace(0, beta_max, 3) if beta_max else [0.0]
    c = drag_per_area(normals, ATM, WALL, chi, beta)
    d = float(c @ polytope(normals, h).areas)
    table = wall_table(ATM, WALL)
    ref = np.mean([panel_loads(mesh, ATM, WALL, a, b, shading="off", table=table).drag_N for a in chi for b in beta])
    assert d == pytest.approx(ref, rel=1e-10)


# --- optimiser --------------------------------------------------------------------------------------------

def test_wulff_shape_without_length_limit():
    """Only the volume constraint: the minimum of sum c_k A_k is the Wulff shape h_k ~ c_k (up to a
    translation), by Minkowski's inequality; no body of that volume has less drag."""
    spec = FreeformSpec(length_m=None, symmetry="axisymmetric", **FAST)
    prob = build_problem(spec)
    c = drag_per_area(prob.normals, ATM, WALL)
    # shift by n.t (sum n_k A_k = 0: the same drag for every closed body) so that every c'_k > 0
    cp = c + prob.normals @ [0.5 * c[0], 0.0, 0.0]
    assert cp.min() > 0
    W = polytope(prob.normals, cp)
    lam = (spec.volume_m3 / W.volume_m3) ** (1.0 / 3.0)
    d_wulff = lam * lam * float(c @ W.areas)
    res = optimise(spec)
    assert -1e-9 < res.drag_N / d_wulff - 1.0 < 1e-6
    P = res.polytope()
    s_opt = np.max(P.vertices @ prob.normals.T, axis=0)
    s_w = lam * np.max(W.vertices @ prob.normals.T, axis=0)
    t, *_ = np.linalg.lstsq(prob.normals, s_w - s_opt, rcond=None)
    assert np.abs(s_opt + prob.normals @ t - s_w).max() < 1e-4 * np.ptp(P.vertices, axis=0).max()


@pytest.mark.parametrize("symmetry", ["axisymmetric", "quad"])
def test_optimum_satisfies_constraints_and_beats_cylinder(symmetry):
    spec = FreeformSpec(symmetry=symmetry, **FAST)
    res = optimise(spec)
    P = res.polytope()
    assert P.volume_m3 == pytest.approx(spec.volume_m3, rel=1e-7)
    assert np.ptp(P.vertices[:, 0]) <= spec.length_m * (1 + 1e-9)
    assert res.drag_N <= res.cylinder_drag_N
    mesh = check_closed(res.mesh())
    assert is_convex(mesh)
    assert panel_loads(mesh, ATM, WALL, shading="off").drag_N == pytest.approx(res.drag_N, rel=1e-10)


def test_revolved_start_is_never_lost():
    """The first start is the best revolved design so far (profile optimiser, piclas objective) as a
    circumscribed polytope: the optimum from it has at most its drag, and meets the constraints."""
    spec = FreeformSpec(symmetry="axisymmetric", n_polar=3, n_azimuth=8, starts=1)
    res = optimise(spec, revolved_start=True)
    (row,) = res.starts
    assert row["start"] == "revolved-t0"
    assert res.drag_N <= row["start_drag_N"]
    assert res.volume_m3 == pytest.approx(spec.volume_m3, rel=1e-7)


def test_payload_box_fits_inside_optimum():
    box = [0.3, 0.09, 0.07]
    spec = FreeformSpec(symmetry="mirror", payload={"box": box}, **FAST)
    res = optimise(spec)
    P = res.polytope()
    xc = 0.5 * (P.vertices[:, 0].min() + P.vertices[:, 0].max())
    corners = np.array([[xc + sx * box[0] / 2, sy * box[1] / 2, sz * box[2] / 2]
                        for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    assert np.max(corners @ res.normals.T - res.h) < 1e-9  # every corner inside every half-space
    assert res.mesh().contains(corners * 0.999 + 0.001 * np.array([xc, 0, 0])).all()
    assert res.volume_m3 == pytest.approx(spec.volume_m3, rel=1e-7)


def test_max_radius_envelope_holds():
    R = 0.055
    spec = FreeformSpec(symmetry="mirror", max_radius_m=R, **FAST)
    res = optimise(spec, surface=Surface(0.2, 0.2))
    r = np.hypot(res.polytope().vertices[:, 1], res.polytope().vertices[:, 2])
    assert r.max() <= R / np.cos(np.pi / spec.n_azimuth) * (1 + 1e-9)
    assert res.volume_m3 == pytest.approx(spec.volume_m3, rel=1e-7)


def test_tail_is_an_exact_slope_over_the_rear_fraction():
    f, L = 0.25, 0.5
    spec = FreeformSpec(symmetry="axisymmetric", tail_fraction=f, **FAST)
    res = optimise(spec)
    P = res.polytope()
    prob = build_problem(spec)
    x0, tol = (1 - f) * L, 1e-9
    assert np.ptp(P.vertices[:, 0]) == pytest.approx(L, rel=1e-12)
    for k, ring in enumerate(P.faces):
        if not ring:
            continue
        xs = P.vertices[ring, 0]
        if 0 < prob.polar_deg[k] < 90:  # windward faces stay ahead of x0
            assert xs.max() <= x0 + tol
        if prob.polar_deg[k] > 90 and k != 1:  # every rear face but the base is a tail face behind x0
            assert prob.polar_deg[k] == pytest.approx(90 + spec.tail_angle_deg)
            assert xs.min() >= x0 - tol and xs.max() == pytest.approx(L)
    assert P.volume_m3 == pytest.approx(spec.volume_m3, rel=1e-7)


def test_payload_that_fits_v_and_l_but_not_the_tail_is_reported():
    """A 0.45 m box of 3.6 dm^3 fits L and V, but not inside a 75 % 8-degree tail of 4 dm^3: no start ends
    feasible, and the error names the values."""
    spec = FreeformSpec(symmetry="quad", tail_fraction=0.75, payload={"box": [0.45, 0.09, 0.09]}, **FAST)
    with pytest.raises(VleoInputError, match="no feasible free-form body.*0.75.*0.45"):
        optimise(spec)


def test_json_round_trip():
    res = optimise(FreeformSpec(symmetry="axisymmetric", **FAST))
    d = json.loads(json.dumps(res.to_json()))
    back = FreeformResult.from_json(d)
    assert np.array_equal(back.h, res.h) and np.array_equal(back.normals, res.normals)
    assert back.drag_N == res.drag_N and back.metrics() == res.metrics()
    assert FreeformSpec.from_config(d["spec"]) == FreeformSpec(**d["spec"])


@pytest.mark.parametrize("cfg, match", [
    ({"symmetry": "hexagonal"}, "hexagonal"),
    ({"payload": {"box": [0.1, 0.0, 0.1]}}, "> 0"),
    ({"payload": {"cylinder": [0.1, -0.02]}}, "> 0"),
    ({"payload": {"box": [0.6, 0.05, 0.05]}}, "0.6"),
    ({"payload": {"box": [0.4, 0.12, 0.1]}}, "volume"),
    ({"payload": {"sphere": [0.1]}}, "sphere"),
    ({"n_polar": 1}, "n_polar"),
    ({"n_azimuth": 2}, "n_azimuth"),
    ({"symmetry": "quad", "n_azimuth": 10}, "multiple of 4"),
    ({"tail_fraction": 1.0}, "tail_fraction"),
    ({"wings": 2}, "wings"),
    ({"max_radius_m": 0.05}, "max_radius_m"),
    ({"max_radius_m": -0.1}, "max_radius_m"),
])
def test_bad_spec_names_the_value(cfg, match):
    with pytest.raises(VleoInputError, match=match):
        FreeformSpec.from_config(cfg)


# --- CLI -------------------------------------------------------------------------------------------------

def test_cli_writes_design_and_mesh(tmp_path):
    from vleo.cli import main

    out, stl = tmp_path / "d.json", tmp_path / "d.stl"
    rc = main(["freeform", "--alpha-t", "0.8", "--g", "0.8", "--symmetry", "axisymmetric", "--n-polar", "3",
               "--n-azimuth", "8", "--starts", "1", "-o", str(out), "--mesh", str(stl)])
    assert rc == 0
    d = json.loads(out.read_text())
    res = FreeformResult.from_json(d)
    import trimesh

    mesh = check_closed(trimesh.load(stl, force="mesh"))
    assert mesh.volume == pytest.approx(4e-3, rel=1e-6)  # STL is float32
    assert res.metrics()["volume_m3"] == pytest.approx(4e-3, rel=1e-7)
    assert d["alpha_t"] == 0.8 and d["spec"]["symmetry"] == "axisymmetric"


@pytest.mark.parametrize("args, match", [
    (["--symmetry", "spiral"], "spiral"),
    (["--payload-box", "0.1", "0", "0.1"], "--payload-box must be in (0, "),
    (["--payload-box", "0.7", "0.05", "0.05"], "0.7"),
    (["--tail", "-5"], "--tail"),
    (["--n-polar", "1"], "--n-polar must be in [2, "),
])
def test_cli_bad_input_exit_2_no_output(tmp_path, capsys, args, match):
    from vleo.cli import main

    out, stl = tmp_path / "d.json", tmp_path / "d.stl"
    rc = main(["freeform", "--alpha-t", "0.8", "--g", "0.8", *args, "-o", str(out), "--mesh", str(stl)])
    assert rc == 2
    assert match in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_same_optimum_whatever_the_blas_thread_count():
    """SLSQP runs under threadpool_limits(1): an optimisation started with 1 or 2 BLAS threads in the
    environment ends at bitwise the same support values (same seed, same numbers)."""
    import subprocess
    import sys

    code = ("import numpy as np; from vleo.design.freeform import FreeformSpec, optimise_freeform; "
            "from vleo.physics.atmosphere import Atmosphere; from vleo.walls import Surface; "
            "r = optimise_freeform(FreeformSpec(symmetry='none', n_polar=3, n_azimuth=8, starts=1), "
            "Atmosphere.paper_350km(), Surface(0.95, 0.95), revolved_start=False); print(r.h.tobytes().hex())")
    outs = []
    for n in ("1", "2"):
        env = {**__import__("os").environ, "OPENBLAS_NUM_THREADS": n, "OMP_NUM_THREADS": n}
        outs.append(subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                                   check=True).stdout.strip())
    assert outs[0] == outs[1]
