"""Flow-field sampling: far from a small body the track-length estimator returns the free stream
(density n_inf, mean velocity V along the flow); the VTK file is a valid STRUCTURED_POINTS dataset."""

import numpy as np
import pytest
import trimesh

from vleo.dsmc import FieldSpec, run_dsmc
from vleo.physics.atmosphere import Atmosphere
from vleo.plots.field import write_field_outputs
from vleo.walls import Surface


@pytest.fixture(scope="module")
def result():
    body = trimesh.creation.icosphere(subdivisions=2, radius=0.01)
    atm = Atmosphere.paper_350km().subset(["O"])
    res = run_dsmc(body, atm, Surface(1.0, 0.0), 400_000, seed=4, threads=1, batches=8,
                   field=FieldSpec(nx=12, ny=12, margin_m=0.2))
    return body, atm, res


def test_free_stream_recovered_away_from_body(result):
    _, atm, res = result
    f = res.field
    n_inf = atm.number_densities.sum()
    # upstream corner cells: reflected molecules from the 1 cm sphere add < 1 %
    for ix, iy in [(0, 0), (0, 11), (1, 1), (1, 10)]:
        assert f.number_density[ix, iy] == pytest.approx(n_inf, rel=0.04)
        assert f.velocity[ix, iy, 0] == pytest.approx(atm.velocity_m_s, rel=0.01)
        assert abs(f.velocity[ix, iy, 1]) < 0.02 * atm.velocity_m_s
    # the whole slab: mean density close to the free stream (a small body barely perturbs it)
    assert np.nanmean(f.number_density) == pytest.approx(n_inf, rel=0.05)


def test_field_files(result, tmp_path):
    body, _, res = result
    paths = write_field_outputs(res.field, tmp_path, body, "test")
    assert [p.name for p in paths] == ["field.vtk", "number_density.png", "velocity.png"]
    lines = paths[0].read_text().splitlines()
    assert lines[0].startswith("# vtk DataFile") and "STRUCTURED_POINTS" in lines[3]
    assert lines[4] == "DIMENSIONS 12 12 1"
    values = np.array(lines[10:10 + 144], float)
    assert np.allclose(values, res.field.number_density.T.ravel(), rtol=1e-6)
    assert paths[1].read_bytes()[:4] == b"\x89PNG"
