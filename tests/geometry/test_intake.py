"""Meshes as CAD tools export them (vleo.geometry.intake): open sheets are two-sided walls in the DSMC and the panel
model, triangle soups are cleaned to the body they describe, volume comes from the union of the closed shells."""

import numpy as np
import pytest
import trimesh

from vleo.aero.loads import panel_loads
from vleo.errors import VleoInputError
from vleo.geometry.flow_facts import projected_area
from vleo.geometry.intake import accept_body, intake, intake_report, two_sided_flags
from vleo.physics.analytic import plate_pressure_shear
from vleo.physics.atmosphere import Atmosphere
from vleo.walls import Surface

N_SIGMA = 3.0
SIDE = 0.2  # m, the square plate's side
SURFACE = Surface(1.0, 0.9)  # alpha_T = 1: the Maxwell wall whose closed form is Schaaf & Chambre's diffuse/specular mix


@pytest.fixture(scope="module")
def atm():
    return Atmosphere.paper_350km()


def plate(theta_deg: float) -> trimesh.Trimesh:
    """A square sheet of two triangles whose plane contains z and makes theta with the free stream (+x)."""
    th = np.radians(theta_deg)
    e1, e2 = SIDE * np.array([np.cos(th), np.sin(th), 0.0]), SIDE * np.array([0.0, 0.0, 1.0])
    v = np.array([-(e1 + e2) / 2, (e1 - e2) / 2, (e1 + e2) / 2, (e2 - e1) / 2])
    return trimesh.Trimesh(v, [[0, 1, 2], [0, 2, 3]], process=False)


def plate_drag_closed_form(atm, theta_deg: float, surface=SURFACE) -> float:
    """Schaaf & Chambre's flat plate, both sides (front at theta, back at -theta), per species, Maxwell mix of
    diffuse (sigma = sigma' = 1) and specular re-emission: drag, N."""
    th = np.radians(theta_deg)
    tw = surface.wall_temperature_K / atm.temperature_K
    drag = 0.0
    for sgn in (1.0, -1.0):
        for s_k, q_k in zip(atm.speed_ratios, 0.5 * atm.partial_densities * atm.velocity_m_s**2):
            cp_d, ct_d = plate_pressure_shear(sgn * th, s_k, 1.0, 1.0, tw)
            cp_s, ct_s = plate_pressure_shear(sgn * th, s_k, 0.0, 0.0, tw)
            cp = surface.g * cp_d + (1 - surface.g) * cp_s
            ct = surface.g * ct_d + (1 - surface.g) * ct_s
            drag += q_k * SIDE**2 * (cp * sgn * np.sin(th) + ct * np.cos(th))
    return float(drag)


def test_a_sheet_is_one_open_two_sided_shell():
    m = accept_body(plate(30.0))
    rep = intake_report(m)
    assert (rep["shells"], rep["closed_shells"], rep["open_shells"], rep["open_edges"]) == (1, 0, 1, 4)
    assert two_sided_flags(m).tolist() == [1, 1]
    assert rep["volume_m3"] == 0.0 and np.isclose(rep["wetted_area_m2"], 2 * SIDE**2, rtol=1e-12)
    assert np.isclose(projected_area(m, [1.0, 0.0, 0.0]), SIDE**2 * np.sin(np.radians(30.0)), rtol=1e-7)


@pytest.mark.parametrize("theta_deg", [0.0, 30.0, 60.0, 90.0])
def test_two_sided_plate_panel_model_matches_schaaf_chambre(atm, theta_deg):
    ref = plate_drag_closed_form(atm, theta_deg)
    loads = panel_loads(plate(theta_deg), atm, SURFACE, model="maxwell", a_ref_m2=SIDE**2)  # 0 m^2 edge-on
    assert abs(loads.drag_N - ref) <= 1e-6 * abs(ref), (loads.drag_N, ref)
    # the winding of a two-sided sheet does not matter
    flipped = plate(theta_deg)
    flipped.faces = flipped.faces[:, ::-1]
    assert np.isclose(panel_loads(flipped, atm, SURFACE, model="maxwell", a_ref_m2=1.0).drag_N, loads.drag_N, rtol=1e-12)


@pytest.mark.parametrize("theta_deg", [0.0, 30.0, 60.0, 90.0])
def test_two_sided_plate_dsmc_matches_schaaf_chambre(atm, theta_deg):
    from vleo.dsmc.api import run_dsmc

    ref = plate_drag_closed_form(atm, theta_deg)
    res = run_dsmc(plate(theta_deg), atm, SURFACE, 200_000, seed=3, threads=2, batches=16, a_ref_m2=SIDE**2)
    assert res.leaked_particles == 0  # every hit from behind is a hit on the sheet's other side
    assert abs(res.drag_N - ref) < N_SIGMA * res.drag_stderr_N, (theta_deg, res.drag_N, res.drag_stderr_N, ref)


def soup_of(mesh: trimesh.Trimesh, flip=(1, 4, 7), duplicate=(0, 5, 9)) -> trimesh.Trimesh:
    """The mesh as a CAD exporter may write it: unshared corners, some triangles flipped, some twice."""
    tri = mesh.triangles.copy()
    tri[list(flip)] = tri[list(flip)][:, ::-1]
    tri = np.vstack([tri, tri[list(duplicate)][:, ::-1]])
    return trimesh.Trimesh(tri.reshape((-1, 3)), np.arange(3 * len(tri)).reshape((-1, 3)), process=False)


def test_box_soup_is_cleaned_to_the_box():
    box = trimesh.creation.box([0.3, 0.1, 0.1])
    m = accept_body(soup_of(box))
    rep = intake_report(m)
    assert rep["duplicates_removed"] == 3 and rep["triangles_flipped"] == 3 and rep["closed_shells"] == 1
    assert rep["open_shells"] == 0 and not two_sided_flags(m).any()
    assert np.isclose(m.volume, box.volume, rtol=1e-12) and np.allclose(rep["center_mass_m"], 0.0, atol=1e-12)
    inside_out = box.copy()
    inside_out.invert()
    rep = intake_report(accept_body(inside_out))
    assert rep["shells_turned_outward"] == 1 and np.isclose(rep["volume_m3"], box.volume, rtol=1e-12)


def test_box_soup_same_drag_as_the_clean_box(atm):
    from vleo.dsmc.api import run_dsmc

    box = trimesh.creation.box([0.3, 0.1, 0.1])
    soup = soup_of(box)
    kw = dict(seed=5, threads=2, batches=8, aoa_deg=10.0)
    clean = run_dsmc(box, atm, SURFACE, 40_000, **kw)
    dirty = run_dsmc(soup, atm, SURFACE, 40_000, **kw)
    assert dirty.leaked_particles == 0 and clean.n_triangles == dirty.n_triangles == 12
    err = np.hypot(clean.drag_stderr_N, dirty.drag_stderr_N)
    assert abs(dirty.drag_N - clean.drag_N) < N_SIGMA * err
    # the same triangles, the same rays: equal to rounding in the triangles' corner order
    assert np.isclose(dirty.drag_N, clean.drag_N, rtol=1e-9)
    p_clean = panel_loads(box, atm, SURFACE, aoa_deg=10.0)
    p_dirty = panel_loads(soup, atm, SURFACE, aoa_deg=10.0)
    assert abs(p_dirty.drag_N - p_clean.drag_N) <= 1e-9 * abs(p_clean.drag_N)


def test_overlapping_boxes_volume_is_the_union():
    a = trimesh.creation.box([0.3, 0.1, 0.1])
    b = a.copy()
    b.apply_translation([0.15, 0.05, 0.0])
    rep = intake_report(intake(trimesh.util.concatenate([a, b])))
    overlap = 0.15 * 0.05 * 0.1
    assert rep["closed_shells"] == 2 and "union" in rep["volume_method"]
    assert np.isclose(rep["volume_m3"], 2 * a.volume - overlap, rtol=1e-6)
    apart = b.copy()
    apart.apply_translation([1.0, 0.0, 0.0])
    rep = intake_report(intake(trimesh.util.concatenate([a, apart])))
    assert "sum" in rep["volume_method"] and np.isclose(rep["volume_m3"], 2 * a.volume, rtol=1e-12)


def test_non_manifold_contact_splits_into_closed_shells():
    """Two boxes sharing one edge (four triangles on it): two closed shells, not an open body."""
    a = trimesh.creation.box([0.1, 0.1, 0.1])
    b = a.copy()
    b.apply_translation([0.1, 0.1, 0.0])
    rep = intake_report(intake(trimesh.util.concatenate([a, b])))
    assert rep["non_manifold_edges"] >= 1 and rep["closed_shells"] == 2 and rep["open_shells"] == 0
    assert np.isclose(rep["volume_m3"], 2 * a.volume, rtol=1e-6)


def test_box_with_a_sheet_panel():
    """A closed bus and a zero-thickness panel: the bus is closed, the panel two-sided, wetted area counts both sides."""
    bus = trimesh.creation.box([0.2, 0.1, 0.1])
    panel = plate(90.0)
    panel.apply_translation([0.0, 0.0, 0.3])
    m = accept_body(trimesh.util.concatenate([bus, panel]))
    rep = intake_report(m)
    assert (rep["closed_shells"], rep["open_shells"]) == (1, 1)
    assert two_sided_flags(m).sum() == 2
    assert np.isclose(rep["wetted_area_m2"], bus.area + 2 * SIDE**2, rtol=1e-12)
    assert np.isclose(rep["volume_m3"], bus.volume, rtol=1e-12)


def test_nothing_left_is_refused():
    v = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0.0]])
    with pytest.raises(VleoInputError, match="degenerate"):
        accept_body(trimesh.Trimesh(v, [[0, 1, 2]], process=False), "m.stl")
    with pytest.raises(VleoInputError, match="non-finite"):
        accept_body(trimesh.Trimesh(v * np.nan, [[0, 1, 3]], process=False), "m.stl")


def test_flat_shell_and_sheet_give_the_same_plate(atm):
    """A plate exported as a squashed box (a flat closed shell: both sides as triangles) and as a single sheet:
    the same panel drag, and in the DSMC the same drag within the error bars, no leaks."""
    from vleo.dsmc.api import run_dsmc

    sheet = plate(60.0)
    # the other side triangulated across the other diagonal and wound the other way: closed, no volume
    squashed = trimesh.Trimesh(sheet.vertices, np.vstack([sheet.faces, [[0, 3, 1], [1, 3, 2]]]), process=False)
    rep = intake_report(accept_body(squashed))
    assert rep["flat_shells"] == 1 and rep["open_shells"] == 0 and rep["duplicates_removed"] == 0
    ref = plate_drag_closed_form(atm, 60.0)
    assert abs(panel_loads(squashed, atm, SURFACE).drag_N - ref) <= 1e-6 * ref
    res = run_dsmc(squashed, atm, SURFACE, 100_000, seed=4, threads=2, batches=16)
    assert res.leaked_particles == 0 and abs(res.drag_N - ref) < N_SIGMA * res.drag_stderr_N


def test_units_auto_reads_metres_or_millimetres():
    from vleo.geometry.mesh_checks import detect_units, in_metres, resolve_units

    assert [detect_units(e) for e in (0.3, 49.0, 300.0, 3000.0, 0.001, 1e6)] == ["m", "m", "mm", "mm", "m", "m"]
    warnings = []
    v = np.array([[0.0, 0.0, 0.0], [500.0, 200.0, 200.0]])
    assert resolve_units(v, "auto", "mesh 'x.stl'", warnings) == "mm" and "read as mm" in warnings[0]
    assert resolve_units(v, "m", "mesh 'x.stl'", warnings) == "m" and len(warnings) == 1  # given: no guess
    assert np.array_equal(in_metres(v, "mm")[1], [0.5, 0.2, 0.2]) and np.array_equal(in_metres(v, "cm")[1], [5, 2, 2])
