"""Sideslip: the free stream u(chi, beta) = (cos chi cos beta, sin chi cos beta, sin beta), lift along
l(chi) = (-sin chi, cos chi, 0), side force along s = u x l (vleo.physics.frames).

For a body of revolution about x, the quarter turn about x that takes y to z takes u(beta, 0) to
u(0, beta) and l(beta, 0) to s(0, beta): drag at (0, beta) equals drag at (beta, 0) and side force at
(0, beta) equals lift at (beta, 0). The equality holds in expectation, not sample by sample: the
injection box and its six faces map onto each other, but the particles of a face group draw different
streams (the groups are numbered by face, and the tangential draws go to the face's cyclic axes), so
the tests compare within error bars. Mirroring z (beta -> -beta on a body symmetric in z) flips the side
force, again within error bars."""

import json

import numpy as np
import pytest
import trimesh

from vleo.cli import main
from vleo.dsmc import run_dsmc
from vleo.errors import VleoInputError
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.frames import side_direction
from vleo.walls import Surface

ATM = Atmosphere.paper_350km()
SURFACE = Surface(0.9, 0.8)
N = 400_000
BETA = 5.0


def x_cylinder(sections=64):
    """Faceted cylinder along x; 64 sections: the quarter turn about x maps the mesh onto itself."""
    c = trimesh.creation.cylinder(radius=0.05, height=0.5, sections=sections)
    c.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
    c.apply_translation([-c.bounds[0, 0], 0, 0])
    return c


def within(a, ea, b, eb, k=4.0):
    return abs(a - b) < k * np.hypot(ea, eb)


@pytest.fixture(scope="module")
def cylinder_runs():
    body = x_cylinder()
    kw = {"threads": 1, "batches": 16}
    return {"pitch": run_dsmc(body, ATM, SURFACE, N, seed=1, aoa_deg=BETA, **kw),
            "slip": run_dsmc(body, ATM, SURFACE, N, seed=2, sideslip_deg=BETA, **kw),
            "slip_neg": run_dsmc(body, ATM, SURFACE, N, seed=3, sideslip_deg=-BETA, **kw)}


def test_body_of_revolution_same_drag_pitched_or_slipping(cylinder_runs):
    pitch, slip = cylinder_runs["pitch"], cylinder_runs["slip"]
    assert pitch.a_ref_m2 == pytest.approx(slip.a_ref_m2, rel=1e-9)
    assert within(pitch.drag_N, pitch.drag_stderr_N, slip.drag_N, slip.drag_stderr_N)
    assert slip.drag_stderr_N < 3e-3 * slip.drag_N


def test_side_force_in_sideslip_equals_lift_in_pitch(cylinder_runs):
    pitch, slip = cylinder_runs["pitch"], cylinder_runs["slip"]
    assert abs(pitch.lift_N) > 10 * pitch.lift_stderr_N  # a real force, not noise
    assert within(slip.side_N, slip.side_stderr_N, pitch.lift_N, pitch.lift_stderr_N)
    # and the other components vanish: no side force in pitch, no lift in sideslip
    assert abs(pitch.side_N) < 4 * pitch.side_stderr_N
    assert abs(slip.lift_N) < 4 * slip.lift_stderr_N
    assert slip.cs == pytest.approx(slip.side_N / (ATM.dynamic_pressure_Pa * slip.a_ref_m2), rel=1e-12)


def test_mirrored_sideslip_flips_the_side_force(cylinder_runs):
    slip, neg = cylinder_runs["slip"], cylinder_runs["slip_neg"]
    assert within(slip.side_N, slip.side_stderr_N, -neg.side_N, neg.side_stderr_N)
    assert within(slip.drag_N, slip.drag_stderr_N, neg.drag_N, neg.drag_stderr_N)
    # the side force is the force vector along s
    s = side_direction(0.0, -BETA)
    assert neg.side_N == pytest.approx(float(neg.force_N @ s), rel=1e-9)


def test_zero_sideslip_changes_no_number():
    box = trimesh.creation.box([0.3, 0.2, 0.1])
    kw = {"seed": 4, "aoa_deg": 7.0, "threads": 1, "batches": 4}
    plain = run_dsmc(box, ATM, SURFACE, 20_000, **kw)
    zero = run_dsmc(box, ATM, SURFACE, 20_000, sideslip_deg=0.0, **kw)
    a, b = plain.to_dict(), zero.to_dict()
    for key in a:
        if key not in ("wall_s", "trace_s"):
            assert a[key] == b[key], key
    assert a["sideslip_deg"] == 0.0 and a["side_N"] == plain.side_N and "cs" in a and "side_stderr_N" in a


@pytest.mark.parametrize("beta", [float("nan"), float("inf"), -float("inf")])
def test_non_finite_sideslip_is_rejected(beta):
    with pytest.raises(VleoInputError, match=f"sideslip must be finite, got {beta!r}"):
        run_dsmc(trimesh.creation.box([0.1, 0.1, 0.1]), ATM, SURFACE, 1000, threads=1, sideslip_deg=beta)


def test_cli_sideslip(tmp_path):
    stl = tmp_path / "box.stl"
    trimesh.creation.box([0.3, 0.2, 0.1]).export(stl)
    out = tmp_path / "r.json"
    assert main(["dsmc", str(stl), "--alpha-t", "1", "--g", "1", "--particles", "20000", "--seed", "1",
                 "--sideslip", "10", "--threads", "1", "--no-progress", "--out", str(out)]) == 0
    r = json.loads(out.read_text())
    assert r["sideslip_deg"] == 10.0 and r["aoa_deg"] == 0.0
    for key in ("side_N", "side_stderr_N", "cs"):
        assert np.isfinite(r[key]), key
    assert r["side_N"] == pytest.approx(float(np.asarray(r["force_N"]) @ side_direction(0.0, 10.0)), rel=1e-9)
    assert r["cs"] != 0.0
