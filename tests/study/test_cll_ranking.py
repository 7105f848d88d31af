"""The workflow's CLL section: the drag-equivalent wall and the ranking table (vleo.study.cll_ranking)."""

import pytest

from vleo.geometry.bodies import MeshResolution
from vleo.geometry.build import reference_body
from vleo.physics.atmosphere import Atmosphere
from vleo.physics.cll import cll_drag
from vleo.study.cll_ranking import equivalent_wall, ranking_markdown, ranking_table


def _dsmc(cd, err=0.001, a_ref=0.01):
    return {"cd": cd, "cd_stderr": err, "a_ref_m2": a_ref, "drag_N": cd * a_ref * 1e-3, "drag_stderr_N": 1e-9,
            "alpha_t": 0.95, "g": 0.95}


def test_equivalent_wall_reproduces_the_target_drag():
    mesh = reference_body(resolution=MeshResolution(n_around=48))[0]
    atm = Atmosphere.paper_350km()
    target = cll_drag(mesh.face_normals, mesh.area_faces, atm, 0.7, 1.0)
    w = equivalent_wall({"drag_N": target, "drag_stderr_N": 1e-9, "alpha_t": 0.8, "g": 0.8}, mesh, atm, 1.0, 300.0)
    assert w["alpha_n"] == pytest.approx(0.7, abs=1e-9)
    assert w["panel_drag_N"] == pytest.approx(target, rel=1e-12) and w["reference_convex"]


def test_ranking_table_flags_a_swap():
    wall = {"alpha_n": 0.9, "sigma_t": 1.0}
    cases = [{"surface": 0.95, "body": "reference", "maxwell": _dsmc(3.0), "cll": _dsmc(3.0), "wall": wall},
             {"surface": 0.95, "body": "opt-a-t25-s0.95", "maxwell": _dsmc(2.0), "cll": _dsmc(2.5), "wall": wall},
             {"surface": 0.95, "body": "opt-c-t25-s0.95", "maxwell": _dsmc(2.2), "cll": _dsmc(2.4), "wall": wall}]
    table, summ = ranking_table(cases, 5.0, 350.0)
    assert list(table["rank_maxwell"]) == [3, 1, 2] and list(table["rank_cll"]) == [3, 2, 1]
    assert table.loc[0, "dlifetime_maxwell_pct"] == 0.0 and table.loc[1, "dlifetime_maxwell_pct"] > 0
    s = summ[0]
    assert s["ranking_changed"] and s["shape_order_changed_at_tails"] == [25] and s["tail_order_changed_for_shapes"] == []
    assert len(s["swaps"]) == 1
    md = ranking_markdown(table, summ)
    assert "changes under CLL" in md and "swapped" in md
    same = [dict(c, cll=c["maxwell"]) for c in cases]
    assert not ranking_table(same, 5.0, 350.0)[1][0]["ranking_changed"]
