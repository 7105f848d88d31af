"""Variance reduction in the appendage cases (vleo.study.appendage_study.run_case(variance_reduction=...),
docs/appendages.md "Variance reduction"): every run type stays unbiased, the first-hit run stays paired with
the all-reflections run, the per-part sums still equal the total, and the numbers do not depend on the
thread count. Per-part error bars come from one run's batch groups (run_dsmc(face_groups=...), one work
slot each). Tolerances: K standard errors of the Monte-Carlo estimate (batches, batch groups or seeds)."""
import numpy as np
import pytest

from vleo.dsmc.api import run_dsmc
from vleo.geometry.bodies import MeshResolution
from vleo.geometry.build import reference_body
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.frames import flow_direction
from vleo.study import appendage_study as app
from vleo.study.parts import batch_part_drag, mean_stderr, multiple_reflection_share, part_forces
from vleo.walls import Surface

VR = ("wall", "strata")
K = 4.0  # batch error bars (16 batches): a 4-sigma miss of a correct estimator has odds ~1e-3
WINGS = {"wings": {"span_m": 0.2, "chord_m": 0.1, "thickness_m": 0.002, "count": 2, "hinge_x_m": 0.4}}
# enough particles for the strata (pilot of 10 %, >= 16 pilot particles and one per batch per stratum)
N, BATCHES = 60000, 16


@pytest.fixture(scope="module")
def body():
    return reference_body(resolution=MeshResolution(n_around=32, n_along=1))


@pytest.fixture(scope="module")
def wings(body):
    return app.build_mesh(body[0], body[1], WINGS, 0)


@pytest.fixture(scope="module")
def atm():
    return Atmosphere.paper_350km()


def recording_run(store):
    def run(mesh, atm, surface, n, **kw):
        res = run_dsmc(mesh, atm, surface, n, **kw)
        store.append((kw, res))
        return res
    return run


@pytest.mark.parametrize("s", [0.2, 0.0])
def test_first_hit_run_reuses_the_strata_and_stays_paired(wings, atm, s):
    mesh, info = wings
    runs = []
    mr = multiple_reflection_share(mesh, atm, Surface(s, s, 300.0), N, seed=5, batches=BATCHES, threads=1,
                                   a_ref_m2=info["a_ref_m2"], run=recording_run(runs), variance_reduction=VR)
    ((kw, full),) = runs  # one run: all reflections, and the first hits alone (first_hits)
    one = full.first_hit
    assert kw["first_hits"] and one.reflection_cap == 1
    fv, ov = full.to_dict()["variance_reduction"], one.to_dict()["variance_reduction"]
    assert isinstance(fv["strata"], int) and fv["strata"] == ov["strata"]  # the strata were used, both tallies
    # same counts -> same particles -> the same first hits: the paired difference is far tighter than the
    # difference of two independent runs would be
    indep = np.hypot(mr["drag_stderr_N"], mr["single_hit_drag_stderr_N"])
    assert mr["mr_drag_stderr_N"] < 0.5 * indep
    # specular-ish walls: wings re-hit molecules that graze the body (as in the plain case)
    assert mr["mr_drag_N"] > K * mr["mr_drag_stderr_N"]


def test_first_hit_run_shares_the_full_runs_particles_only_with_the_shared_pilot(wings, atm):
    """pilot_max_reflections: with the full run's cap in its pilot, the first-hit run injects the same
    particles (a particle hits in one run iff it hits in the other: equal hit counts, exactly); with its own
    pilot (cap 1) the strata counts, hence the particles, differ."""
    mesh, info = wings
    kw = dict(seed=5, batches=BATCHES, threads=1, a_ref_m2=info["a_ref_m2"], variance_reduction=VR)
    s = Surface(0.0, 0.0, 300.0)
    full = run_dsmc(mesh, atm, s, N, **kw)
    own = run_dsmc(mesh, atm, s, N, max_reflections=1, **kw)
    shared = run_dsmc(mesh, atm, s, N, max_reflections=1, pilot_max_reflections=full.reflection_cap, **kw)
    assert shared.hits["hitting_fraction"] == full.hits["hitting_fraction"]
    assert own.hits["hitting_fraction"] != full.hits["hitting_fraction"]
    plain = [run_dsmc(mesh, atm, s, N, seed=5, batches=BATCHES, threads=1, a_ref_m2=info["a_ref_m2"],
                      max_reflections=m) for m in (full.reflection_cap, 1)]
    assert plain[0].hits["hitting_fraction"] == plain[1].hits["hitting_fraction"]  # as without VR


@pytest.mark.parametrize("s, aoa", [(0.2, 4.0), (0.0, 0.0), (0.95, 4.0)])
def test_first_hit_drag_with_vr_matches_the_exact_panel_model_on_a_convex_body(body, atm, s, aoa):
    """On a convex body every hit is a first hit and nothing is shaded: the panel model is the exact
    expectation of the first-hit drag, so the VR estimate must agree within K of its error bar."""
    mesh, info = body
    surf = Surface(s, s, 300.0)
    mr = multiple_reflection_share(mesh, atm, surf, N, seed=9, aoa_deg=aoa, batches=BATCHES, threads=1,
                                   a_ref_m2=info["a_ref_m2"], variance_reduction=VR)
    exact = float(app.panel(mesh, atm, surf, aoa).drag_N)
    assert abs(mr["single_hit_drag_N"] - exact) < K * mr["single_hit_drag_stderr_N"]
    assert abs(mr["drag_N"] - exact) < K * mr["drag_stderr_N"]
    assert mr["mr_drag_N"] == pytest.approx(0.0, abs=1e-12 * exact)  # convex: no re-hits, same particles


def _cut(mesh):
    """nose / side / tail labels of the reference cylinder (by face normal)."""
    nx = mesh.face_normals[:, 0]
    return np.where(nx < -0.5, 0, np.where(nx > 0.5, 2, 1))


@pytest.mark.parametrize("vr", [(), VR])
def test_per_part_drag_from_the_batches_matches_the_exact_panel_model_per_part(body, atm, vr):
    """Per-part drag and error bars from ONE run's batch groups (face_groups; 32 batches -> 16 samples of 2
    batches), plain and with VR, on a convex body cut into nose / side / tail: each part within K_GROUPS
    standard errors of the panel model's per-part drag (exact there), and the parts of every sample sum to
    that sample's total drag (its batches' mean) to 1e-10."""
    k_groups = 4.5  # Student t with 15 dof: P(|t| > 4.5) ~ 4e-4 per part
    mesh, info = body
    lab = _cut(mesh)
    surf = Surface(0.2, 0.2, 300.0)
    res = run_dsmc(mesh, atm, surf, 32 * 6000, seed=21, batches=32, threads=1, a_ref_m2=info["a_ref_m2"],
                   aoa_deg=4.0, variance_reduction=vr, face_groups=lab)
    samples = batch_part_drag(res)
    assert samples.shape == (16, 3)
    drag, err = mean_stderr(samples)
    pl = app.panel(mesh, atm, surf, 4.0)
    exact = np.bincount(lab, weights=pl.panel_force_N @ flow_direction(4.0), minlength=3)
    assert np.all(np.abs(drag - exact) < k_groups * err), (drag - exact) / err
    slot_total = np.array([res.batch_drag_N[s::16].mean() for s in range(16)])  # slot s owns s, s + 16
    assert np.allclose(samples.sum(axis=1), slot_total, rtol=1e-10, atol=0)
    assert drag.sum() == pytest.approx(res.drag_N, rel=1e-10)
    assert np.allclose(drag, part_forces(res, lab, 3)["drag_N"], rtol=1e-10)


def test_face_groups_change_no_number_of_the_run(body, atm):
    """face_groups only adds the per-sample group tally: drag, its error bar and the surface tally are the
    same bits (32 batches: the slot count stays 16); with 20 batches the slots become 10 (a divisor), and
    the run's numbers change at most by rounding (the same particles, summed in other slots)."""
    mesh, info = body
    lab = _cut(mesh)
    kw = dict(seed=4, threads=1, a_ref_m2=info["a_ref_m2"], variance_reduction=VR)
    a = run_dsmc(mesh, atm, Surface(0.95, 0.95, 300.0), N, batches=32, **kw)
    b = run_dsmc(mesh, atm, Surface(0.95, 0.95, 300.0), N, batches=32, face_groups=lab, **kw)
    assert (a.drag_N, a.drag_stderr_N) == (b.drag_N, b.drag_stderr_N)
    assert np.array_equal(a.surface.force, b.surface.force) and a.group_batch_force_N is None
    c = run_dsmc(mesh, atm, Surface(0.95, 0.95, 300.0), N, batches=20, face_groups=lab, **kw)
    d = run_dsmc(mesh, atm, Surface(0.95, 0.95, 300.0), N, batches=20, **kw)
    assert c.group_batch_force_N.shape == (10, 3, 3) and c.drag_N == d.drag_N
    assert np.allclose(c.surface.force, d.surface.force, rtol=1e-12, atol=1e-12 * np.abs(d.surface.force).max())
    with pytest.raises(Exception, match="face_groups"):
        run_dsmc(mesh, atm, Surface(0.95, 0.95, 300.0), N, batches=32, face_groups=lab[:-1], **kw)


def test_batch_error_bars_agree_with_the_seeds(wings, atm):
    """The two per-part schemes estimate the same expectation: the wings' and the body's drag from the
    batch groups of one run and from 8 independent seeds agree within K combined standard errors."""
    mesh, info = wings
    args = (mesh, info["face_part"], info["part_names"], atm, Surface(0.95, 0.95, 300.0), 0.0, N)
    rest = (3, 32, 1, info["a_ref_m2"])
    batch = app.run_case(*args, 0, *rest)
    seeds = app.run_case(*args, 8, *rest)
    assert batch["n_seeds"] == 16 and seeds["n_seeds"] == 8 and batch["n_runs"] == 1 and seeds["n_runs"] == 9
    for kind in ("body", "wing"):
        err = np.hypot(batch[f"drag_{kind}_stderr_N"], seeds[f"drag_{kind}_stderr_N"])
        assert abs(batch[f"drag_{kind}_N"] - seeds[f"drag_{kind}_N"]) < K * err, kind


def test_vr_case_parts_sum_to_the_total_and_agree_with_the_plain_case(wings, body, atm):
    mesh, info = wings
    args = (mesh, info["face_part"], info["part_names"], atm, Surface(0.2, 0.2, 300.0), 0.0, N, 4, 3, BATCHES, 1,
            info["a_ref_m2"])
    runs = []
    vr = app.run_case(*args, base_mesh=body[0], base_a_ref_m2=body[1]["a_ref_m2"], variance_reduction=VR,
                      run=recording_run(runs))
    assert all(kw.get("variance_reduction") == VR for kw, _ in runs) and len(runs) == 1 + 4 + 1
    tallied = [runs[0][1], runs[0][1].first_hit] + [r for _, r in runs[1:-1]]
    for r in tallied:  # the per-triangle tally carries the same conditional means: parts sum to the total
        assert part_forces(r, info["face_part"], 3)["drag_N"].sum() == pytest.approx(r.drag_N, rel=1e-10)
    # the batch-group scheme (n_seeds 0): one run on the appendage mesh (all reflections and first hits), every
    # sample's parts sum to its total in both tallies
    runs0 = []
    vr0 = app.run_case(*args[:7], 0, *args[8:], variance_reduction=VR, run=recording_run(runs0))
    assert len(runs0) == 1 and vr0["drag_dsmc_N"] == vr["drag_dsmc_N"]
    for r in (runs0[0][1], runs0[0][1].first_hit):
        n_s = batch_part_drag(r).shape[0]  # 16 batches -> 16 slots of one batch each
        per_slot = np.array([r.batch_drag_N[s::n_s].mean() for s in range(n_s)])
        assert n_s == 16 and np.allclose(batch_part_drag(r).sum(axis=1), per_slot, rtol=1e-10, atol=0)
    err = np.hypot(vr0["drag_wing_stderr_N"], vr["drag_wing_stderr_N"])
    assert abs(vr0["drag_wing_N"] - vr["drag_wing_N"]) < K * err
    plain = app.run_case(*args, base_mesh=body[0], base_a_ref_m2=body[1]["a_ref_m2"])
    assert vr["leaked_particles"] == 0 and vr["lost_particles"] == 0
    for key in ("drag_dsmc_N", "drag_first_hit_dsmc_N", "drag_base_dsmc_N"):
        err = np.hypot(vr[key.replace("_N", "_stderr_N")], plain[key.replace("_N", "_stderr_N")])
        assert abs(vr[key] - plain[key]) < K * err, key
    err = np.hypot(vr["multi_reflection_stderr_pct"], plain["multi_reflection_stderr_pct"])
    assert abs(vr["multi_reflection_pct"] - plain["multi_reflection_pct"]) < K * err


def test_vr_case_same_numbers_on_1_and_2_threads(wings, atm):
    mesh, info = wings
    rows = [app.run_case(mesh, info["face_part"], info["part_names"], atm, Surface(0.2, 0.2, 300.0), 4.0, N, 0, 3,
                         BATCHES, t, info["a_ref_m2"], variance_reduction=VR) for t in (1, 2)]
    for r in rows:
        r.pop("wall_s")
    assert rows[0] == rows[1]


def test_config_check_refuses_one_seed_and_too_few_particles():
    """appendages.seeds = 1 gives no error bar, and particles below 7 species x 6 faces x batches cannot
    start a run: the config check stops Snakemake naming the key (before any job)."""
    from pathlib import Path

    import yaml

    from vleo.runtime.config_check import _appendage_errors

    app_cfg = yaml.safe_load((Path(__file__).parents[2] / "config" / "config.yaml").read_text())["appendages"]
    assert _appendage_errors(app_cfg, 32, 0.5) == []
    errors = _appendage_errors(dict(app_cfg, seeds=1), 32, 0.5)
    assert len(errors) == 1 and "appendages.seeds = 1" in errors[0]
    errors = _appendage_errors(dict(app_cfg, particles=1000), 32, 0.5)
    assert len(errors) == 1 and "appendages.particles = 1000" in errors[0]
    errors = _appendage_errors(dict(app_cfg, particles=10000, seeds=8), 32, 0.5)
    assert len(errors) == 1 and "appendages.particles / appendages.seeds = 1250" in errors[0]
