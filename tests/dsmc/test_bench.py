"""`vleo.dsmc.bench`: the benchmark's contract (its rays, its pairs of DSMC and Embree timings)."""

import numpy as np
import pytest
import trimesh

from vleo.dsmc.bench import bench_mesh, markdown
from vleo.walls import Surface


@pytest.fixture(scope="module")
def row():
    sphere = trimesh.creation.icosphere(subdivisions=2, radius=0.25)
    return bench_mesh("icosphere 2", sphere, 10_000, 1, Surface(0.95, 0.95), repeats=3)


def test_bench_counts_one_ray_per_first_flight_and_per_reflection(row):
    # a sphere is convex: no ray after a reflection hits it again, and nothing leaks or hits the cap, so the
    # physics needs one ray per particle plus one per wall hit
    assert row["rays"] == row["particles"] + round(row["hits_per_particle"] * row["particles"])
    # the convex shortcut casts only the first flights
    assert row["rays_cast"] == row["particles"]


def test_bench_pairs_each_dsmc_run_with_an_embree_cast_of_the_same_rays(row):
    pytest.importorskip("embreex")
    pairs = row["dsmc_over_embree_pairs"]
    assert len(pairs) == row["repeats"] == 3
    assert min(pairs) <= row["dsmc_over_embree_paired"] <= max(pairs)
    assert row["dsmc_over_embree_paired"] == pytest.approx(float(np.median(pairs)))
    # the same rays hit the same body in both casters (float32 Embree against the watertight double test:
    # only rays that graze an edge can differ)
    assert row["hit_agreement_with_embree"] > 0.999
    assert "dsmc_over_embree_paired" in markdown([row]).splitlines()[0]
