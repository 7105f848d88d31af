"""run_dsmc(first_hits=True): one run tallies all reflections and, beside them, each particle's first hit alone.
The first-hit result must be the run stopped at the first hit (max_reflections=1, with the full run's strata
pilot) in every number but the timings, and the full result the run without first_hits, for any thread count."""

import numba
import numpy as np
import pytest
import trimesh
from dsmc_compare import assert_same_results  # tests/ is on sys.path (rootdir conftest)

import vleo.dsmc.api as api
from vleo.dsmc import FieldSpec, run_dsmc
from vleo.errors import VleoInputError
from vleo.physics.atmosphere import Atmosphere
from vleo.walls import CllSurface, Surface

ATM = Atmosphere.paper_350km()
TIMINGS = ("wall_s", "trace_s")


def _ring():
    ring = trimesh.creation.annulus(r_min=0.04, r_max=0.06, height=0.2, sections=32)
    ring.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
    return ring


def _same_record(a, b):
    """Every JSON number but the timings (and the pilot's own time), the batch drags, surface, profile, and the
    face groups' samples: equal in every bit."""
    assert_same_results(a, b)
    da, db = a.to_dict(), b.to_dict()
    for d in (da, db):
        for k in TIMINGS:
            d.pop(k)
        d["variance_reduction"].pop("pilot_s", None)
    assert da == db
    assert np.array_equal(a.surface.heat_W, b.surface.heat_W)
    assert np.array_equal(a.profile.drag_stderr_N, b.profile.drag_stderr_N)
    if a.group_batch_force_N is not None or b.group_batch_force_N is not None:
        assert np.array_equal(a.group_batch_force_N, b.group_batch_force_N)


@pytest.mark.parametrize("threads", [1, 2])
@pytest.mark.parametrize("vr", [None, "wall,strata"])
@pytest.mark.parametrize("road", [0, 10**9])  # api.SORTED_FIRST_MIN_TRIANGLES: sorted first flights, or in the loop
def test_first_hits_are_the_run_stopped_at_the_first_hit_in_every_bit(monkeypatch, threads, vr, road):
    """Ring at an angle of attack (a tenth of the hitting molecules hit again), face groups, plain and
    variance-reduced, both first-flight roads."""
    if threads > numba.config.NUMBA_NUM_THREADS:
        pytest.skip("needs two numba threads")
    monkeypatch.setattr(api, "SORTED_FIRST_MIN_TRIANGLES", road)
    mesh = _ring()
    kw = dict(seed=5, aoa_deg=4.0, batches=8, threads=threads, variance_reduction=vr,
              face_groups=np.arange(len(mesh.faces)) % 3)
    s = Surface(0.3, 0.2)
    both = run_dsmc(mesh, ATM, s, 24_000, first_hits=True, **kw)
    alone = run_dsmc(mesh, ATM, s, 24_000, **kw)
    capped = run_dsmc(mesh, ATM, s, 24_000, max_reflections=1, pilot_max_reflections=alone.reflection_cap, **kw)
    assert both.hits["multiple_reflection_fraction"] > 0.02  # re-hits were traced past the first-hit tally
    assert alone.first_hit is None and capped.reflection_cap == 1
    _same_record(both, alone)
    _same_record(both.first_hit, capped)
    assert both.first_hit.drag_N != both.drag_N


def test_first_hits_on_the_cll_wall_and_the_convex_shortcut():
    """CLL wall on the ring; on a convex box every hit is a first hit: the two tallies are one."""
    kw = dict(seed=2, batches=4, threads=1)
    cll = CllSurface(0.6, 0.4)
    both = run_dsmc(_ring(), ATM, cll, 12_000, aoa_deg=6.0, first_hits=True, **kw)
    _same_record(both.first_hit, run_dsmc(_ring(), ATM, cll, 12_000, aoa_deg=6.0, max_reflections=1, **kw))
    box = trimesh.creation.box([0.3, 0.1, 0.1])
    both = run_dsmc(box, ATM, Surface(0.9, 0.7), 12_000, aoa_deg=3.0, first_hits=True, **kw)
    assert both.convex_shortcut and both.first_hit.drag_N == both.drag_N
    assert np.array_equal(both.first_hit.surface.force, both.surface.force)
    assert both.first_hit.hits["rays_cast"] == both.hits["rays_cast"] == both.n_particles


def test_first_hits_count_the_leaks_of_the_run_stopped_at_the_first_hit():
    """A closed box beside a smaller inside-out one (closed, consistently wound, positive volume in all, so the
    DSMC takes it): a ray reaching the small box meets a triangle from behind, a leak. Some leak on their first
    ray, others after a reflection off the big box (the capped run counts those as stopped at its cap)."""
    big = trimesh.creation.box([0.3, 0.2, 0.2])
    small = trimesh.creation.box([0.1, 0.1, 0.1])
    small.apply_translation([0.0, 0.22, 0.0])
    small.invert()
    mesh = trimesh.util.concatenate([big, small])
    kw = dict(seed=4, aoa_deg=10.0, batches=4, threads=1)
    s = Surface(0.0, 0.0)  # specular: reflections off the big box's side go on towards the small one
    both = run_dsmc(mesh, ATM, s, 20_000, first_hits=True, **kw)
    capped = run_dsmc(mesh, ATM, s, 20_000, max_reflections=1, **kw)
    assert 0 < capped.leaked_particles < both.leaked_particles  # both kinds of leak happened
    _same_record(both.first_hit, capped)


def test_first_hits_refuse_a_flow_field():
    with pytest.raises(VleoInputError, match="first_hits"):
        run_dsmc(_ring(), ATM, Surface(0.5, 0.5), 4000, batches=4, threads=1, first_hits=True,
                 field=FieldSpec(nx=4, ny=4))
