"""Appendages: parametrisation, watertight labelled unions, per-part DSMC breakdown and the validation cases
with independent answers (Sentman on convex boxes, Schaaf & Chambre plates, tandem-plate shielding)."""

import numpy as np
import pytest
import trimesh

from vleo.errors import VleoInputError
from vleo.geometry.appendages import (
    BoomSpec,
    FinSpec,
    WingSpec,
    attach_appendages,
    attach_solids,
    build_parts,
    panel_frame,
    part_labels_by_centroid,
    part_solid_mesh,
    two_wing_reference,
)
from vleo.geometry.build import reference_body
from vleo.physics.analytic import plate_pressure_shear
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.frames import flow_direction
from vleo.physics.sentman import panel_forces
from vleo.study.parts import (
    multiple_reflection_share,
    part_breakdown,
    part_forces,
    shielding_fraction,
    square_plate_blocked_fraction,
)
from vleo.walls import Surface

N_SIGMA = 4.0


@pytest.fixture(scope="module")
def body():
    return reference_body()[0]


@pytest.fixture(scope="module")
def atm():
    return Atmosphere.paper_350km()


def box(extents, centre=(0.0, 0.0, 0.0), rot_z_deg=0.0):
    """Closed box mesh (trimesh), turned by rot_z_deg about z, centred at `centre`."""
    tf = trimesh.transformations.rotation_matrix(np.radians(rot_z_deg), [0, 0, 1])
    tf[:3, 3] = centre
    return trimesh.creation.box(extents=extents, transform=tf)


def run(mesh, atm, surface, n, seed=1, **kw):
    from vleo.dsmc.api import run_dsmc

    return run_dsmc(mesh, atm, surface, n, seed=seed, **kw)


# ------------------------------------------------------------------------------------------ parametrisation
@pytest.mark.parametrize("kw, word", [
    (dict(span_m=0.0, chord_m=0.1), "span_m"),
    (dict(span_m=-0.1, chord_m=0.1), "span_m"),
    (dict(span_m=0.1, chord_m=0.0), "chord_m"),
    (dict(span_m=0.1, chord_m=0.1, thickness_m=5e-4), "thickness_m"),
    (dict(span_m=0.1, chord_m=0.1, count=5), "count"),
    (dict(span_m=0.1, chord_m=0.1, count=0), "count"),
    (dict(span_m=0.1, chord_m=0.1, cant_deg=95), "cant_deg"),
    (dict(span_m=0.1, chord_m=0.1, feather_deg=float("nan")), "feather_deg"),
    (dict(span_m=0.1, chord_m=0.1, name="body"), "name"),
])
def test_wing_spec_rejects_bad_values(kw, word):
    with pytest.raises(VleoInputError, match=word):
        WingSpec(**kw)


@pytest.mark.parametrize("cls, kw, word", [
    (FinSpec, dict(count=4, length_m=0.0, width_m=0.05, flare_deg=10), "length_m"),
    (FinSpec, dict(count=4, length_m=0.1, width_m=0.05, flare_deg=-1), "flare_deg"),
    (FinSpec, dict(count=4, length_m=0.1, width_m=0.05, flare_deg=10, thickness_m=1e-4), "thickness_m"),
    (BoomSpec, dict(length_m=0.3, diameter_m=5e-4), "diameter_m"),
    (BoomSpec, dict(length_m=-1, diameter_m=5e-3), "length_m"),
    (BoomSpec, dict(length_m=0.3, diameter_m=5e-3, direction=(0, 0, 0)), "direction"),
])
def test_fin_boom_specs_reject_bad_values(cls, kw, word):
    with pytest.raises(VleoInputError, match=word):
        cls(**kw)


def test_inside_and_intersecting_appendages_are_refused(body):
    with pytest.raises(VleoInputError, match="entirely inside"):
        attach_appendages(body, [WingSpec(span_m=0.01, chord_m=0.02, hinge_radius_m=0.01, count=1)])
    with pytest.raises(VleoInputError, match="intersect"):
        attach_appendages(body, [WingSpec(0.2, 0.1, count=1, name="a"), WingSpec(0.2, 0.1, count=1, name="b")])
    with pytest.raises(VleoInputError, match="boom and wing0 intersect"):
        attach_appendages(body, [BoomSpec(0.3, 0.005, (0, 1, 1)), WingSpec(0.2, 0.1, count=2, azimuth_deg=0)])
    with pytest.raises(VleoInputError, match="hinge_x_m"):
        attach_appendages(body, [WingSpec(0.2, 0.1, hinge_x_m=0.7)])
    with pytest.raises(VleoInputError, match="unique"):
        attach_appendages(body, [BoomSpec(0.1, 0.005, (0, 0, 1)), BoomSpec(0.1, 0.005, (0, 0, -1))])


def test_panel_frame_incidence():
    for cant, feather in [(0, 0), (30, 0), (0, 40), (60, 20), (90, 0), (0, 90)]:
        d, c, n = panel_frame(cant, feather, 37.0)
        assert np.allclose([d @ d, c @ c, n @ n], 1) and abs(d @ c) < 1e-12 and abs(d @ n) < 1e-12
        # inclination of the panel to the free stream: asin(cos(feather) cos(cant))
        assert np.isclose(abs(n[0]), np.cos(np.radians(feather)) * np.cos(np.radians(cant)), atol=1e-12)


# ---------------------------------------------------------------------------------------- union and labels
CONFIGS = {
    "wings_cant0": [WingSpec(0.2, 0.1, count=2, hinge_x_m=0.4, azimuth_deg=90)],
    "wings_cant45_feather30": [WingSpec(0.2, 0.1, count=3, hinge_x_m=0.3, cant_deg=45, feather_deg=30)],
    "wings_cant90": [WingSpec(0.2, 0.1, count=2, hinge_x_m=0.4, cant_deg=90, azimuth_deg=90)],
    "wings_1mm_4": [WingSpec(0.15, 0.05, thickness_m=1e-3, count=4, hinge_x_m=0.1, cant_deg=20)],
    "fins_boom_wings": [FinSpec(4, 0.1, 0.05, 20), BoomSpec(0.3, 0.005, (0, 1, 1), origin_m=(0.1, 0, 0)),
                        WingSpec(0.2, 0.1, count=2, azimuth_deg=0)],
    "forward_boom": [BoomSpec(0.2, 0.004, (-1, 0, 0), origin_m=(0.05, 0, 0))],
}


@pytest.mark.parametrize("name", list(CONFIGS))
def test_union_is_watertight_and_labels_match_the_solids(body, name):
    specs = CONFIGS[name]
    mesh, info = attach_appendages(body, specs)
    assert info["watertight"] and info["winding_consistent"] and mesh.is_volume and info["genus"] == 0
    lab = info["face_part"]
    assert lab.shape == (len(mesh.faces),) and set(np.unique(lab)) == set(range(len(info["part_names"])))
    # labels from manifold3d's run tracking agree with an independent test: which part's solid surface
    # the triangle's centroid lies on
    parts = build_parts(body, specs)
    solids = {"body": body, **{p.name: part_solid_mesh(p) for p in parts}}
    assert (part_labels_by_centroid(mesh, solids) == lab).all()
    wet = sum(p["wetted_area_m2"] for p in info["parts"].values())
    assert np.isclose(wet, info["area_m2"], rtol=1e-12)
    assert info["volume_m3"] > body.volume


@pytest.mark.parametrize("kind", ["a", "b", "c", "ring1", "ring2", "ring3"])
def test_appendages_attach_to_every_body_of_the_study(kind):
    from vleo.design.profile_io import synthetic_profile
    from vleo.geometry.bodies import MeshResolution
    from vleo.geometry.build import profile_body, ring_body

    res = MeshResolution(64, 1)
    if kind.startswith("ring"):
        body, _, _ = ring_body(int(kind[-1]), resolution=res)
        specs = [WingSpec(0.2, 0.1, count=2, azimuth_deg=90)]
    else:
        x, f = synthetic_profile(kind, 20.0)
        body, _ = profile_body(x, f, kind, res)
        specs = [WingSpec(0.2, 0.1, count=2, azimuth_deg=90, hinge_x_m=0.3), FinSpec(4, 0.08, 0.04, 15),
                 BoomSpec(0.2, 0.004, (-1, 0, 0), origin_m=(0.05, 0, 0))]
    mesh, info = attach_appendages(body, specs)
    assert info["watertight"] and mesh.body_count == 1 and info["genus"] == (1 if kind.startswith("ring") else 0)
    assert all(p["n_faces"] > 0 for p in info["parts"].values())


def test_detached_wing_is_refused(body):
    with pytest.raises(VleoInputError, match="not attached"):
        attach_appendages(body, [WingSpec(0.1, 0.05, count=1, hinge_radius_m=0.3)])


def test_reference_area_of_face_on_and_edge_on_wings(body):
    binfo = reference_body()[1]
    r, a_body = 1.02 * binfo["radius_m"], binfo["a_ref_m2"]
    span, chord, t = 0.2, 0.1, 2e-3
    face_on = two_wing_reference(cant_deg=0, feather_deg=0, span_m=span, chord_m=chord, thickness_m=t)[1]
    gap = np.sqrt(r**2 + (0.5 * chord + t) ** 2) - r
    # the wings' shadow, plus at most the root fittings' slivers outside the round body
    assert a_body + 2 * span * chord <= face_on["a_ref_m2"] <= a_body + 2 * span * chord + 2 * chord * gap
    edge_on = two_wing_reference(cant_deg=0, feather_deg=90, span_m=span, chord_m=chord, thickness_m=t)[1]
    assert np.isclose(edge_on["a_ref_m2"], a_body + 2 * span * t, rtol=2e-3)


# ---------------------------------------------------------------------------------- per-part breakdown
def test_part_forces_add_up_to_the_total(atm):
    mesh, info = two_wing_reference(cant_deg=30)
    res = run(mesh, atm, Surface(0.95, 0.95), 200_000)
    pf = part_forces(res, info["face_part"], len(info["part_names"]))
    assert np.allclose(pf["force_N"].sum(axis=0), res.force_N, rtol=1e-10, atol=1e-18)
    assert np.isclose(pf["drag_N"].sum(), res.drag_N, rtol=1e-10)
    # the two wings are mirror images: equal drag within the noise
    assert abs(pf["drag_N"][1] - pf["drag_N"][2]) < 0.02 * pf["drag_N"][1]


def test_refined_union_same_surface_and_part_moments(atm):
    """max_edge_m splits triangles in plane: same volume, area, labels; with small triangles the centroid
    moments of the parts add up to the DSMC's hit-point moment (pitch, at 5 deg)."""
    coarse, ci = two_wing_reference(cant_deg=30)
    fine, fi = two_wing_reference(cant_deg=30, max_edge_m=0.02)
    assert len(fine.faces) > 10 * len(coarse.faces) and fi["watertight"]
    assert np.isclose(fi["volume_m3"], ci["volume_m3"], rtol=1e-12) and np.isclose(fi["area_m2"], ci["area_m2"], rtol=1e-12)
    for name in ci["part_names"]:
        assert np.isclose(fi["parts"][name]["wetted_area_m2"], ci["parts"][name]["wetted_area_m2"], rtol=1e-9)
    res = run(fine, atm, Surface(0.95, 0.95), 300_000, aoa_deg=5.0)
    pf = part_forces(res, fi["face_part"], 3)
    assert abs(pf["moment_Nm"].sum(axis=0)[2] / res.moment_Nm[2] - 1) < 3e-3


def test_part_breakdown_error_bars_and_mr_share_callable(atm):
    mesh, info = two_wing_reference(cant_deg=30)
    bd = part_breakdown(mesh, info["face_part"], info["part_names"], atm, Surface(0.95, 0.95), 400_000,
                        n_seeds=4)
    assert bd.n_seeds == 4 and np.all(bd.drag_stderr_N > 0)
    assert np.isclose(bd.drag_N.sum(), bd.total_drag_N, rtol=1e-10)
    assert abs(bd.drag_N[1] - bd.drag_N[2]) < N_SIGMA * np.hypot(bd.drag_stderr_N[1], bd.drag_stderr_N[2])
    # the single-hit drag can come from any model taking the mesh (the workflow uses vleo.aero.panel_loads)
    mr = multiple_reflection_share(mesh, atm, Surface(0.95, 0.95), 100_000, single_hit=lambda m: 1e-5)
    assert mr["single_hit_drag_N"] == 1e-5 and np.isclose(mr["mr_drag_N"], mr["drag_N"] - 1e-5)
    # DSMC single-hit reference: the re-hit drag per part adds up to the re-hit drag
    mr = multiple_reflection_share(mesh, atm, Surface(0.0, 0.0), 100_000, face_part=info["face_part"])
    assert np.isclose(mr["part_mr_drag_N"].sum(), mr["mr_drag_N"], rtol=1e-8)
    assert mr["mr_drag_N"] > 10 * mr["mr_drag_stderr_N"]  # specular wings behind the body side: re-hits add drag


# ------------------------------------------------------------------------------------- validation cases
def _sentman(mesh, atm, surface, aoa=0.0, faces=None):
    f = panel_forces(mesh.face_normals, mesh.area_faces, atm, surface, aoa, model="sentman")
    if faces is not None:
        f = f[faces]
    return float(f.sum(axis=0) @ flow_direction(aoa))


def test_edge_on_thin_plate_matches_sentman(atm):
    """Edge-on plate 0.2 x 0.1 x 0.002 m: drag from the leading edge and the shear on the faces; the box is
    convex, so Sentman's Maxwell panel sum is exact at alpha_T = 1."""
    plate = box((0.2, 0.1, 0.002))
    for g in (0.95, 0.0):
        res = run(plate, atm, Surface(1.0, g), 400_000, convex_shortcut=False)
        ref = _sentman(plate, atm, Surface(1.0, g))
        assert res.hits["multiple_reflection_fraction"] == 0.0 and res.leaked_particles == 0
        assert abs(res.drag_N - ref) < N_SIGMA * res.drag_stderr_N + 1e-3 * abs(ref), (g, res.drag_N, ref)


@pytest.mark.parametrize("theta_deg", [15.0, 45.0])
def test_plate_at_incidence_matches_schaaf_chambre(atm, theta_deg):
    """Thin box at incidence theta: front and back faces against Schaaf & Chambre's flat plate
    (plate_pressure_shear per species, Maxwell mix of diffuse and specular), edges by Sentman."""
    span, chord, t = 0.1, 0.2, 0.002
    plate = box((t, span, chord), rot_z_deg=-(90.0 - theta_deg))  # normal of the big faces at theta to -x
    surface = Surface(1.0, 0.95)
    n = plate.face_normals
    th = np.radians(theta_deg)
    n_back = np.array([np.sin(th), -np.cos(th), 0.0])  # the box's x axis after the turn
    front, back = n @ n_back < -0.999, n @ n_back > 0.999
    area_big = span * chord
    assert np.isclose(plate.area_faces[front].sum(), area_big) and np.isclose(plate.area_faces[back].sum(), area_big)
    tw = surface.wall_temperature_K / atm.temperature_K
    drag_sc = 0.0
    for _side, sgn in ((front, 1.0), (back, -1.0)):
        for s_k, q_k in zip(atm.speed_ratios, 0.5 * atm.partial_densities * atm.velocity_m_s**2):
            cp_d, ct_d = plate_pressure_shear(sgn * th, s_k, 1.0, 1.0, tw)
            cp_s, ct_s = plate_pressure_shear(sgn * th, s_k, 0.0, 0.0, tw)
            cp = surface.g * cp_d + (1 - surface.g) * cp_s
            ct = surface.g * ct_d + (1 - surface.g) * ct_s
            # pressure along the inward normal, shear along the flow's tangential direction (cos theta)
            drag_sc += q_k * area_big * (cp * sgn * np.sin(th) + ct * np.cos(th))
    edges = ~(front | back)
    labels = np.where(front, 0, np.where(back, 1, 2))
    res = run(plate, atm, surface, 400_000, convex_shortcut=False)
    pf = part_forces(res, labels, 3)
    ref_total = drag_sc + _sentman(plate, atm, surface, faces=edges)
    assert np.isclose(_sentman(plate, atm, surface), ref_total, rtol=1e-9)  # Sentman == S&C on the faces
    assert abs(res.drag_N - ref_total) < N_SIGMA * res.drag_stderr_N + 1e-3 * ref_total
    # faces separately (no per-face error bar: 1 %; the front face carries almost all of the drag)
    assert np.isclose(pf["drag_N"][0] + pf["drag_N"][1], drag_sc, rtol=1e-2)


def test_tandem_plates_shielding(atm):
    """Two face-on square plates (0.1 m, 2 mm thick) 0.05 m apart: the rear plate sees only the molecules
    whose lateral thermal velocity carries them round the front plate. Independent estimate: the
    hyperthermal straight-line blocking fraction (square_plate_blocked_fraction), species-weighted by
    Sentman's front-face drag."""
    h, t, gap = 0.05, 0.002, 0.05
    front = box((t, 2 * h, 2 * h), centre=(0.0, 0, 0))
    rear = box((t, 2 * h, 2 * h), centre=(gap + t, 0, 0))
    mesh, info = attach_solids(front, {"rear": rear})
    assert info["watertight"] and len(mesh.split(only_watertight=True)) == 2
    surface = Surface(1.0, 0.95)
    res = run(mesh, atm, surface, 600_000, seed=3)
    alone = run(rear, atm, surface, 600_000, seed=4)
    pf = part_forces(res, info["face_part"], 2)
    assert res.leaked_particles == 0 and res.lost_particles == 0
    face = rear.face_normals @ flow_direction() < -0.999
    d_face = np.array([_sentman(rear, atm.subset([sp]), surface, faces=face) for sp in atm.species])
    blocked = square_plate_blocked_fraction(h, gap + t, atm.speed_ratios)
    expected = float((d_face * blocked).sum() / _sentman(rear, atm, surface))
    rel_err = alone.drag_stderr_N / alone.drag_N
    shield, _ = shielding_fraction(pf["drag_N"][1], alone.drag_N, 0.0, alone.drag_stderr_N)
    assert 0.5 < shield < 1.0
    assert abs(shield - expected) < 0.02, (shield, expected)  # O(1/s^2) model error
    # the front plate still meets the undisturbed stream: its drag changes only by the molecules the rear
    # plate re-emits upstream onto its back face (which push it forward)
    assert pf["drag_N"][0] < alone.drag_N * (1 + N_SIGMA * rel_err)
    assert res.hits["multiple_reflection_fraction"] > 0


@pytest.mark.parametrize("g, aoa", [(0.0, 0.0), (0.0, 2.0), (1.0, 0.0)])
def test_box_with_nose_fins_no_rehits(atm, g, aoa):
    """Box body with two fins in its nose plane (a cross-shaped nose plate, fins 0.1 m beyond a 0.1 m box):
    with specular walls no molecule can hit twice: the nose plane is the foremost plane (reflections leave
    upstream), every other lit face looks outward into empty space, and the body's +-y sides lie in the fins'
    shadow. Independent answer: Sentman's Maxwell forces on the convex parts (plate and body box) with the
    covered and shadowed faces (body nose, body +-y sides) left out. Two hyperthermal species (O, N2:
    s >= 7.3, so the only way onto the +-y sides is over the fins' z edges near the corners, ~4e-4 of the
    hits). With diffuse walls those few corner hits re-emit onto the fins' back: re-hits ~1e-4."""
    gas = atm.subset(["O", "N2"])
    a, length, fin, t = 0.05, 0.1, 0.1, 0.002
    body = box((length, 2 * a, 2 * a), centre=(0.5 * length, 0, 0))
    plate = box((t, 2 * (a + fin), 2 * a), centre=(0.5 * t - 1e-3, 0, 0))  # 1 mm ahead, 1 mm into the body
    mesh, _ = attach_solids(body, {"fins": plate})
    surface = Surface(1.0, g)
    mr = multiple_reflection_share(mesh, gas, surface, 400_000, seed=1, aoa_deg=aoa)
    # the hit statistics count particles, not weights: the injection puts at least one particle per batch on
    # every box face with flux, so a few molecules of weight ~exp(-s^2) ~ 1e-24 come from downstream and
    # can hit the back faces twice. Weighted, the re-hits carry no drag.
    if g == 0.0:
        assert mr["multiple_reflection_fraction"] < 1e-5
        assert abs(mr["mr_drag_N"]) < 1e-12 * mr["drag_N"]
    else:
        assert mr["multiple_reflection_fraction"] < 3e-4
        assert abs(mr["mr_drag_N"]) < 1e-4 * mr["drag_N"]
    res = run(mesh, gas, surface, 400_000, aoa_deg=aoa)
    assert res.leaked_particles == 0 and res.lost_particles == 0
    exposed = box((length - 1e-3, 2 * a, 2 * a), centre=(0.5 * (length + 1e-3), 0, 0))  # behind the plate
    n = exposed.face_normals
    keep = ~(np.isclose(n[:, 0], -1) | np.isclose(np.abs(n[:, 1]), 1))  # no nose, no +-y sides
    ref = _sentman(plate, gas, surface, aoa) + _sentman(exposed, gas, surface, aoa, faces=keep)
    # the plate's back face over the body's nose is covered too, but sees no flux at s > 7. Diffuse walls: the
    # corner hits on the +-y sides (left out of the reference) each take a molecule's whole axial momentum,
    # ~1e-3 of the drag; specular walls: grazing hits there exchange almost none.
    tol = 1e-4 if g == 0.0 else 2e-3
    assert abs(res.drag_N - ref) < N_SIGMA * res.drag_stderr_N + tol * ref, (res.drag_N, ref)


@pytest.mark.parametrize("g", [0.95, 0.2, 0.0])
def test_no_leaks_on_1mm_parts(atm, g):
    body = reference_body()[0]
    mesh, info = attach_appendages(body, [WingSpec(0.15, 0.08, thickness_m=1e-3, count=2, hinge_x_m=0.35,
                                                   cant_deg=40, azimuth_deg=90),
                                          FinSpec(4, 0.08, 0.04, 30, thickness_m=1e-3),
                                          BoomSpec(0.2, 1e-3, (0, 1, 0), origin_m=(0.2, 0, 0))])
    res = run(mesh, atm, Surface(g, g), 300_000, seed=7)
    assert res.leaked_particles == 0 and res.lost_particles == 0 and res.reflection_cap_hits == 0
    assert info["watertight"]
