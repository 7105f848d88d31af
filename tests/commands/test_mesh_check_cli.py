"""`vleo mesh check MESH [--json OUT] [--repair OUT]`: the report of a CAD-style file, and a repair that never
destroys (vleo.commands.meshcheck)."""

import json

import numpy as np
import trimesh

from vleo.cli import main
from vleo.geometry.intake import intake_report
from vleo.geometry.mesh_io import load_mesh


def _cad_export(path, offset=(0.0, 0.0, 0.0), scale=1.0):
    """A 300 x 100 x 100 mm box as a soup (3 triangles flipped, 3 given twice) and a 200 x 100 mm panel sheet."""
    box = trimesh.creation.box([300.0, 100.0, 100.0])
    tri = box.triangles.copy()
    tri[[1, 4, 7]] = tri[[1, 4, 7]][:, ::-1]
    panel = np.array([[[0, 60, -50], [0, 60, 50], [0, 260, 50]], [[0, 60, -50], [0, 260, 50], [0, 260, -50]]], float)
    tri = np.vstack([tri, tri[:3], panel]) * scale + np.asarray(offset)
    mesh = trimesh.Trimesh(tri.reshape((-1, 3)), np.arange(3 * len(tri)).reshape((-1, 3)), process=False)
    mesh.export(path)
    return path


def test_report_of_a_cad_export(tmp_path, capsys):
    path = _cad_export(tmp_path / "sat.stl")
    assert main(["mesh", "check", str(path), "--units", "mm", "--json", str(tmp_path / "r.json")]) == 0
    out = capsys.readouterr().out
    assert "2 (1 closed, 1 open sheets)" in out and "likely units of the file: mm" in out
    rep = json.loads((tmp_path / "r.json").read_text())
    assert rep["duplicates_removed"] == 3 and rep["triangles_flipped"] == 3 and rep["open_edges"] == 4
    assert np.isclose(rep["volume_m3"], 0.3 * 0.1 * 0.1, rtol=1e-9)
    assert np.isclose(rep["wetted_area_m2"], 2 * (0.03 + 0.03 + 0.01) + 2 * 0.02, rtol=1e-9)
    assert np.isclose(rep["a_ref_m2"], 0.01 + 0.02, rtol=1e-7)  # the box end and the panel, face-on to +x
    assert set(rep["commands"]) == {"dsmc", "aero/stability", "decay"}


def test_repair_writes_the_cleaned_mesh(tmp_path, capsys):
    path = _cad_export(tmp_path / "sat.obj")
    before = path.read_bytes()
    assert main(["mesh", "check", str(path), "--repair", str(tmp_path / "clean.ply")]) == 0
    assert path.read_bytes() == before  # the input is never changed
    rep = intake_report(load_mesh(tmp_path / "clean.ply"))
    assert (rep["duplicates_removed"], rep["closed_shells"], rep["open_shells"]) == (0, 1, 1)


def test_repair_that_would_change_the_body_is_refused(tmp_path, capsys):
    """Far from the origin an STL's float32 corners cannot hold the body: the written file would enclose another
    volume, so the repair is refused in one line, exit 2, and nothing is written."""
    path = _cad_export(tmp_path / "far.obj", offset=(3e4, 0.0, 0.0), scale=1e-3)  # float32 steps 2 mm there
    out = tmp_path / "clean.stl"
    assert main(["mesh", "check", str(path), "--repair", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("vleo mesh check: error: --repair refused") and not out.exists()


def test_missing_file_is_one_line(tmp_path, capsys):
    assert main(["mesh", "check", str(tmp_path / "none.stl")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "none.stl" in err[0]


def test_every_command_flies_the_cad_export_in_millimetres(tmp_path, capsys):
    """The soup-and-panel export in mm, `--units auto`: read in mm with one warning, cleaned with a note, and the
    cleaning recorded in each command's JSON; dsmc and aero agree on the frontal area."""
    path = _cad_export(tmp_path / "sat.stl")
    common = ["--alpha-t", "1", "--g", "0.9", "--units", "auto"]
    runs = {"dsmc": ["--particles", "20000", "--seed", "1", "--threads", "1", "--no-progress",
                     "--out", str(tmp_path / "r.json")],
            "aero": ["--aoa", "0,5", "--out", str(tmp_path / "db.csv")],
            "stability": ["--out", str(tmp_path / "s.json")]}
    meta = {}
    for cmd, extra in runs.items():
        assert main([cmd, str(path)] + common + extra) == 0, cmd
        err = capsys.readouterr().err
        assert err.count("read as mm") == 1 and "cleaned" in err, (cmd, err)
        out = tmp_path / {"dsmc": "r.json", "aero": "db.json", "stability": "s.json"}[cmd]
        meta[cmd] = json.loads(out.read_text())
        assert meta[cmd]["mesh_units"] == "mm" and meta[cmd]["mesh_intake"]["open_shells"] == 1, cmd
    assert np.isclose(meta["dsmc"]["a_ref_m2"], 0.03, rtol=1e-7) and np.isclose(meta["aero"]["a_ref_m2"], 0.03,
                                                                                rtol=1e-7)
    assert meta["dsmc"]["leaked_particles"] == 0
