"""A valid closed body far from the origin flies as at the origin in `vleo dsmc`, `vleo aero` and `vleo stability`:
every tolerance (the DSMC's wall nudge, injection pad and BVH slack, the mesh checks, the shading rays' lift) is
relative to the body's size, and what runs in float32 (Embree's shading rays, the frontal-area projection) sees the
body moved near the origin.

The far copies are written as OBJ with 17 digits: float64 holds a coordinate near 1e6 m to ulp(1e6) = 1.2e-10 m,
about 1e-9 of these 0.1-0.4 m bodies, so that is the closest the far body can be to the one at the origin; the
tolerances below follow from it."""

import json

import numpy as np
import pandas as pd
import pytest
import trimesh

from vleo.cli import main
from vleo.geometry.bodies import MeshResolution
from vleo.geometry.build import reference_body

SHIFT = [1e6, 1e6, 1e6]


def _l_shape():
    """A small front box shading part of a wide rear one: concave, so aero and stability cast shading rays and the
    DSMC's particles hit the body more than once."""
    front = trimesh.creation.box([0.1, 0.1, 0.1])
    front.apply_translation([0.05, 0.0, 0.0])
    rear = trimesh.creation.box([0.1, 0.3, 0.3])
    rear.apply_translation([0.15, 0.0, 0.0])
    return front.union(rear)


def _cone():
    """Apex at x = 0 into the flow, base at x = 0.4 m: statically stable about its volume centroid."""
    c = trimesh.creation.cone(0.1, 0.4, sections=64)
    c.apply_transform(trimesh.transformations.rotation_matrix(-np.pi / 2, [0, 1, 0]))
    c.apply_translation([0.4, 0.0, 0.0])
    return c


@pytest.fixture(scope="module")
def bodies(tmp_path_factory):
    """{name: (path at the origin, path 1e6 m away along every axis)}."""
    d = tmp_path_factory.mktemp("far")
    made = {"cylinder": reference_body(resolution=MeshResolution(n_around=48, n_along=1))[0], "l_shape": _l_shape(),
            "cone": _cone()}
    paths = {}
    for name, mesh in made.items():
        far = mesh.copy()
        far.apply_translation(SHIFT)
        paths[name] = []
        for tag, m in (("near", mesh), ("far", far)):
            p = d / f"{name}_{tag}.obj"
            p.write_text(m.export(file_type="obj", digits=17))
            paths[name].append(p)
    return paths


@pytest.mark.parametrize("name", ["cylinder", "l_shape"])
def test_dsmc_gives_the_far_body_the_drag_of_the_one_at_the_origin(bodies, tmp_path, name):
    """Same seed, same particles: only a particle grazing an edge within ~1e-9 of the body's size can change its
    fate, so C_D agrees far inside its error bar (0.3-0.5 % here) and to 1e-6 relative (measured: ~1e-8)."""
    res = []
    for path in bodies[name]:
        out = tmp_path / f"{path.stem}.json"
        assert main(["dsmc", str(path), "--alpha-t", "0.95", "--g", "0.95", "--particles", "20000", "--seed", "1",
                     "--batches", "8", "--threads", "1", "--aoa", "5", "--no-progress", "--out", str(out)]) == 0
        res.append(json.loads(out.read_text()))
    near, far = res
    assert abs(far["cd"] - near["cd"]) < near["cd_stderr"]
    assert far["cd"] == pytest.approx(near["cd"], rel=1e-6)
    assert far["drag_stderr_N"] == pytest.approx(near["drag_stderr_N"], rel=1e-6)
    assert far["leaked_particles"] == near["leaked_particles"] == 0


@pytest.mark.parametrize("name", ["cylinder", "l_shape", "cone"])
def test_aero_gives_the_far_body_the_coefficients_of_the_one_at_the_origin(bodies, tmp_path, name):
    """The panel model is deterministic: C_D to 1e-9 relative (rounding of the coordinates), the shaded fraction
    of the concave body exactly (before the shading rays were cast near the origin, Embree's float32 shaded the
    whole far L-shape)."""
    dbs = []
    for path in bodies[name]:
        out = tmp_path / f"{path.stem}.csv"
        assert main(["aero", str(path), "--alpha-t", "0.95", "--g", "0.95", "--aoa", "0,5,10", "--sideslip", "0,5",
                     "--shading-samples", "3", "--out", str(out)]) == 0
        dbs.append(pd.read_csv(out))
    near, far = dbs
    np.testing.assert_allclose(far["cd"], near["cd"], rtol=1e-9)
    np.testing.assert_allclose(far["cl"], near["cl"], rtol=1e-9, atol=1e-9 * near["cd"].abs().max())
    np.testing.assert_allclose(far["c_pitch"], near["c_pitch"], rtol=0, atol=1e-8 * near["cd"].abs().max())
    np.testing.assert_array_equal(far["shaded_fraction"], near["shaded_fraction"])
    if name == "l_shape":
        assert near["shaded_fraction"].max() > 0  # the check above tested shading rays, not only lit panels
    # the CSV's 10 significant digits hold x = 1e6 m to 1e-3 m (the JSON of `vleo stability` keeps all, below)
    np.testing.assert_allclose(far["cp_x_m"] - SHIFT[0], near["cp_x_m"], rtol=0, atol=1e-3)


@pytest.mark.parametrize("name", ["cone", "l_shape"])
def test_stability_gives_the_far_body_the_verdict_and_margins_of_the_one_at_the_origin(bodies, tmp_path, name):
    """Margins in % of L, measured from the nose wherever it lies (the CG's aft limit was measured from x = 0: 2.5e8
    % L for the far cone); the CG at the volume centroid lies inside (a float32 `contains` could put it outside)."""
    res = []
    for path in bodies[name]:
        out = tmp_path / f"{path.stem}.json"
        assert main(["stability", str(path), "--alpha-t", "0.95", "--g", "0.95", "--out", str(out)]) == 0
        res.append(json.loads(out.read_text()))
    near, far = res
    assert far["verdict"] == near["verdict"] == "stable"
    assert far["warnings"] == near["warnings"] == []
    for key in ("static_margin_pct_L", "static_margin_pitch_pct_L", "static_margin_yaw_pct_L", "cg_aft_limit_pct_L"):
        assert far[key] == pytest.approx(near[key], abs=1e-6), key
    for key in ("cm_alpha_per_rad", "cn_beta_per_rad", "cd0"):
        assert far[key] == pytest.approx(near[key], rel=1e-6), key
    assert far["cp_x_m"] - SHIFT[0] == pytest.approx(near["cp_x_m"], abs=1e-8)
