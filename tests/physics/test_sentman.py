import numpy as np
import pytest
import trimesh

from vleo.physics.analytic import plate_pressure_shear, sphere_cd_diffuse, sphere_cd_specular
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.sentman import mesh_forces, panel_forces, sentman_coefficient_vector
from vleo.walls import Surface

S, TW_TI = 7.35, 300.0 / 1056.6


def _sphere(subdivisions=6, radius=0.3):
    return trimesh.creation.icosphere(subdivisions=subdivisions, radius=radius)


@pytest.mark.parametrize("species", [("O",), ("H",), None])
def test_fine_sphere_matches_closed_form_diffuse(species):
    atm = Atmosphere.paper_350km()
    if species:
        atm = atm.subset(species)
    mesh = _sphere()
    drag = mesh_forces(mesh, atm, Surface(1.0, 1.0))["drag_N"]
    r = 0.3
    cd = sum(w * sphere_cd_diffuse(s, 300.0 / atm.temperature_K) for w, s in zip(atm.mass_fractions, atm.speed_ratios))
    # icosphere faceting: projected area and panel angles converge as 1/N_faces; 81920 faces -> < 0.1 %
    assert drag == pytest.approx(cd * atm.dynamic_pressure_Pa * np.pi * r**2, rel=1e-3)


def test_fine_sphere_matches_closed_form_specular():
    atm = Atmosphere.paper_350km().subset(["O"])
    drag = mesh_forces(_sphere(), atm, Surface(0.0, 0.0))["drag_N"]
    cd = sphere_cd_specular(atm.speed_ratios[0])
    assert drag == pytest.approx(cd * atm.dynamic_pressure_Pa * np.pi * 0.3**2, rel=1e-3)


@pytest.mark.parametrize("theta_deg", [0.0, 30.0, 60.0, 90.0])
@pytest.mark.parametrize("sig, sig_p", [(1.0, 1.0), (0.0, 0.0), (0.7, 0.4)])
def test_flat_plate_matches_schaaf_chambre(theta_deg, sig, sig_p):
    # plate lying along the flow at theta = 0, facing it at 90 deg; outward normal points into the flow
    th = np.radians(theta_deg)
    n_out = np.array([-np.sin(th), np.cos(th), 0.0]) * np.array([1, -1, 1])  # (-sin, -cos, 0)
    n_in = -n_out
    u = np.array([1.0, 0.0, 0.0])
    c = sentman_coefficient_vector(n_in[None], u, S, sig, sig_p, TW_TI)[0]
    cp, ct = plate_pressure_shear(th, S, sig, sig_p, TW_TI)
    tangent = u - (u @ n_in) * n_in
    tangent = tangent / np.linalg.norm(tangent) if np.linalg.norm(tangent) > 1e-12 else tangent
    assert c @ n_in == pytest.approx(cp, rel=1e-10)
    assert c @ tangent == pytest.approx(ct, rel=1e-10, abs=1e-14)
    assert c @ u == pytest.approx(cp * np.sin(th) + ct * np.cos(th), rel=1e-10)


def test_sentman_mix_is_linear_in_g():
    atm = Atmosphere.paper_350km()
    mesh = _sphere(3)
    f = [panel_forces(mesh.face_normals, mesh.area_faces, atm, Surface(1.0, g), model="sentman").sum(0) for g in (0.0, 0.4, 1.0)]
    np.testing.assert_allclose(f[1], 0.6 * f[0] + 0.4 * f[2], rtol=0, atol=1e-12 * abs(f[2][0]))


def test_appendix_b_equals_the_sentman_mix_at_full_accommodation():
    atm = Atmosphere.paper_350km()
    mesh = _sphere(3)
    a = mesh_forces(mesh, atm, Surface(1.0, 1.0), model="appendix_b")["drag_N"]
    b = mesh_forces(mesh, atm, Surface(1.0, 1.0), model="sentman")["drag_N"]
    assert a == pytest.approx(b, rel=1e-12)


def test_sphere_lift_vanishes_and_aoa_rotates_drag():
    atm = Atmosphere.paper_350km()
    res0 = mesh_forces(_sphere(4), atm, Surface(0.95, 0.95))
    res4 = mesh_forces(_sphere(4), atm, Surface(0.95, 0.95), aoa_deg=4.0)
    assert abs(res0["lift_N"]) < 1e-6 * res0["drag_N"]
    assert res4["drag_N"] == pytest.approx(res0["drag_N"], rel=2e-3)  # a faceted sphere is nearly isotropic
