"""Panel loads as geometry: closed-form sphere, moments and reference points, symmetry, shading."""

import numpy as np
import pytest
import trimesh
from bodies import cone, cup

from vleo.aero import centre_of_pressure_x, database, panel_loads
from vleo.geometry.build import reference_body, ring_body
from vleo.geometry.flow_facts import projected_area
from vleo.physics.analytic import sphere_cd_diffuse, sphere_cd_specular
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.frames import flow_direction
from vleo.walls import Surface

ATM = Atmosphere.paper_350km()
R = 0.1
SPHERE = trimesh.creation.icosphere(5, radius=R)  # 20480 panels
# Faceting: the icosphere's panels sit inside the sphere and are tilted against the true normals. Against
# the closed form evaluated with the mesh's own frontal area the panel drag differs by 2.1e-5 (diffuse)
# and 1.8e-5 (specular) on this 20480-panel mesh (measured); the tolerance leaves a factor 5.
FACETING = 1e-4


@pytest.mark.parametrize("g", [1.0, 0.0])
def test_sphere_closed_form(g):
    """Sphere, alpha_T = 1 (diffuse) and specular: drag = sum_k q_k A Cd_k(s_k) on the mesh's frontal area."""
    a_front = projected_area(SPHERE, [1.0, 0.0, 0.0])
    tw = 300.0 / ATM.temperature_K
    cd = sphere_cd_diffuse(ATM.speed_ratios, tw) if g == 1.0 else sphere_cd_specular(ATM.speed_ratios)
    closed = float((0.5 * ATM.partial_densities * ATM.velocity_m_s**2 * cd).sum() * a_front)
    res = panel_loads(SPHERE, ATM, Surface(1.0, g))
    assert res.drag_N == pytest.approx(closed, rel=FACETING)
    assert res.a_ref_m2 == pytest.approx(a_front, rel=1e-12)


def test_sphere_about_its_centre_has_no_moment():
    """Every panel force of a sphere passes (to faceting) through its centre: |M| << |F| r."""
    res = panel_loads(SPHERE, ATM, Surface(0.8, 0.8), 17.0, -6.0, ref_point=[0.0, 0.0, 0.0])
    assert np.linalg.norm(res.moment_Nm) < 1e-4 * np.linalg.norm(res.force_N) * R


def test_moving_the_reference_point_transfers_the_moment():
    """M(r_new) = M(r_old) + (r_old - r_new) x F, exactly (1e-12 of |F| |dr|)."""
    body = cone()
    r_old, r_new = np.array([0.1, 0.01, -0.02]), np.array([0.35, -0.03, 0.05])
    a = panel_loads(body, ATM, Surface(0.7, 0.9), 8.0, 4.0, ref_point=r_old)
    b = panel_loads(body, ATM, Surface(0.7, 0.9), 8.0, 4.0, ref_point=r_new)
    np.testing.assert_allclose(a.force_N, b.force_N, rtol=0, atol=0)
    expect = a.moment_Nm + np.cross(r_old - r_new, a.force_N)
    assert np.abs(b.moment_Nm - expect).max() < 1e-12 * np.linalg.norm(a.force_N) * np.linalg.norm(r_old - r_new)
    default = panel_loads(body, ATM, Surface(0.7, 0.9), 8.0, 4.0)
    np.testing.assert_allclose(default.ref_point_m, body.center_mass, rtol=1e-12)


def test_centre_of_pressure_zeroes_the_transverse_moment():
    """About (cp_x, y_ref, z_ref) the pitch and yaw moments of the resultant vanish (line crosses the axis)."""
    body, _ = reference_body()
    res = panel_loads(body, ATM, Surface(0.9, 0.9), 6.0)
    cp = np.array([res.cp_x_m, *res.ref_point_m[1:]])
    m_cp = res.moment_Nm + np.cross(res.ref_point_m - cp, res.force_N)
    assert np.hypot(m_cp[1], m_cp[2]) < 1e-9 * np.linalg.norm(res.force_N) * res.l_ref_m
    assert 0.0 < res.cp_x_m < res.l_ref_m  # a cylinder at incidence: between nose and tail
    assert np.isnan(centre_of_pressure_x(np.array([1.0, 0.0, 0.0]), np.zeros(3), np.zeros(3)))


def test_revolved_body_is_mirror_symmetric():
    """Reference cylinder (revolved, 192 sections): no side force at sideslip 0; C_L, C_pitch odd and C_D
    even in the angle of attack; C_S odd in sideslip (1e-9 of the largest coefficient)."""
    body, _ = reference_body()
    aoa = np.array([-8.0, -3.0, 0.0, 3.0, 8.0])
    db = database(body, ATM, Surface(0.9, 0.9), aoa, [0.0]).set_index("aoa_deg")
    tol = 1e-9 * db["cd"].abs().max()
    assert db["cs"].abs().max() < tol and db["cz"].abs().max() < tol
    for a in aoa:
        assert abs(db.loc[a, "cl"] + db.loc[-a, "cl"]) < tol
        assert abs(db.loc[a, "c_pitch"] + db.loc[-a, "c_pitch"]) < tol
        assert abs(db.loc[a, "cd"] - db.loc[-a, "cd"]) < tol
    side = database(body, ATM, Surface(0.9, 0.9), [4.0], [-5.0, 5.0])
    assert abs(side["cs"].sum()) < tol and abs(side["cd"].diff().iloc[1]) < tol


def test_database_rows_match_single_attitudes():
    body = cone()
    db = database(body, ATM, Surface(0.8, 0.8), [-5.0, 5.0], [0.0, 3.0], ref_point=[0.2, 0.0, 0.0])
    assert list(db[["aoa_deg", "sideslip_deg"]].itertuples(index=False, name=None)) == [
        (-5.0, 0.0), (-5.0, 3.0), (5.0, 0.0), (5.0, 3.0)]
    one = panel_loads(body, ATM, Surface(0.8, 0.8), 5.0, 3.0, ref_point=[0.2, 0.0, 0.0])
    row = db.iloc[3]
    assert row["drag_N"] == pytest.approx(one.drag_N, rel=1e-14)
    assert row["c_pitch"] == pytest.approx(one.moment_Nm[2] / (one.q_Pa * one.a_ref_m2 * one.l_ref_m), rel=1e-14)
    assert row["c_yaw"] == pytest.approx(one.moment_Nm[1] / (one.q_Pa * one.a_ref_m2 * one.l_ref_m), rel=1e-14)
    assert row["cx"] == pytest.approx(one.force_N[0] / (one.q_Pa * one.a_ref_m2), rel=1e-14)


def test_convex_body_is_never_shaded():
    res = panel_loads(cone(), ATM, Surface(0.9, 0.9), 10.0, shading="on")  # rays cast although convex
    assert res.convex and res.shaded_fraction == 0.0 and np.all(res.lit_fraction == 1.0)


@pytest.mark.parametrize("make,aoa", [(cup, 20.0), (lambda: ring_body(2)[0], 20.0)], ids=["cup", "ring2"])
def test_concave_lit_area_is_the_silhouette(make, aoa):
    """Concave body: a shaded fraction in (0, 1), and the lit forward panels' projected area equals the body's
    silhouette (each upstream ray meets exactly one lit panel), within 0.5 % with 4x4 samples per panel."""
    body = make()
    res = panel_loads(body, ATM, Surface(0.9, 0.9), aoa, shading_samples=4)
    assert not res.convex and 0.0 < res.shaded_fraction < 1.0
    u = flow_direction(aoa)
    lit_proj = float(np.clip(-(body.face_normals @ u), 0, None) @ (body.area_faces * res.lit_fraction))
    assert lit_proj == pytest.approx(projected_area(body, u), rel=5e-3)
    off = panel_loads(body, ATM, Surface(0.9, 0.9), aoa, shading="off")
    assert off.shaded_fraction == 0.0 and lit_proj < 0.99 * float(np.clip(-(body.face_normals @ u), 0, None)
                                                                     @ body.area_faces)


def test_convexity_flag():
    """Convex: sphere, cone, reference cylinder; not convex: a finely faceted annulus (genus 1, locally
    almost flat: trimesh's own is_convex misjudges such meshes) and the cup."""
    from vleo.geometry.convexity import is_convex

    assert is_convex(SPHERE) and is_convex(cone()) and is_convex(reference_body()[0])
    assert not is_convex(trimesh.creation.annulus(0.09, 0.1, 0.3, sections=2048))
    assert not is_convex(cup())
