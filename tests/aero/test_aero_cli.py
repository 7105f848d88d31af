"""`vleo aero` contract: CSV columns, JSON sidecar, PNG, ranges; bad input -> exit 2 and no output file."""

import json

import numpy as np
import pandas as pd
import pytest
import trimesh
from bodies import cone

from vleo.cli import main
from vleo.commands.aero import parse_angles
from vleo.errors import VleoInputError

COLUMNS = ["aoa_deg", "sideslip_deg", "fx_N", "fy_N", "fz_N", "mx_Nm", "my_Nm", "mz_Nm", "drag_N", "lift_N",
           "side_N", "cd", "cl", "cs", "cx", "cy", "cz", "c_roll", "c_pitch", "c_yaw", "a_ref_m2", "l_ref_m",
           "cp_x_m", "shaded_fraction"]


@pytest.fixture(scope="module")
def meshes(tmp_path_factory):
    d = tmp_path_factory.mktemp("mesh")
    cone().export(d / "cone.stl")
    open_box = trimesh.creation.box([0.1, 0.1, 0.1])
    open_box.update_faces(np.arange(len(open_box.faces) - 2))
    open_box.export(d / "open.stl")
    return d


def test_cli_writes_database(meshes, tmp_path, capsys):
    out = tmp_path / "db.csv"
    rc = main(["aero", str(meshes / "cone.stl"), "--alpha-t", "0.9", "--g", "0.95", "--aoa", "-4:4:2",
               "--sideslip", "-3,0,3", "--cg", "0.25,0,0", "--png", "--out", str(out)])
    assert rc == 0
    df = pd.read_csv(out)
    assert list(df.columns[:len(COLUMNS)]) == COLUMNS
    assert len(df) == 15 and sorted(set(df["aoa_deg"])) == [-4, -2, 0, 2, 4]
    meta = json.loads(out.with_suffix(".json").read_text())
    for key in ("model", "alpha_t", "g", "wall_temperature_K", "atmosphere", "reference_point_m", "a_ref_m2",
                "l_ref_m", "convex", "vleo_version", "warnings"):
        assert key in meta, key
    assert meta["model"] == "maxwell" and meta["reference_point_m"] == [0.25, 0.0, 0.0] and meta["convex"]
    assert meta["warnings"] == [] and "warning" not in capsys.readouterr().err
    assert out.with_suffix(".png").stat().st_size > 1000
    # the cone is axisymmetric: C_pitch(aoa) = -C_pitch(-aoa) at zero sideslip
    z = df[df["sideslip_deg"] == 0].set_index("aoa_deg")
    assert z.loc[4, "c_pitch"] == pytest.approx(-z.loc[-4, "c_pitch"], rel=1e-6)


def test_cg_outside_the_body_is_a_warning(meshes, tmp_path, capsys):
    out = tmp_path / "db.csv"
    assert main(["aero", str(meshes / "cone.stl"), "--alpha-t", "1", "--g", "1", "--cg", "2,0,0", "--model",
                 "sentman", "--out", str(out)]) == 0
    assert "outside the mesh bounding box" in capsys.readouterr().err
    assert "outside" in json.loads(out.with_suffix(".json").read_text())["warnings"][0]


@pytest.mark.parametrize("mesh,args,message", [
    ("missing.stl", [], "does not exist"),
    ("cone.stl", ["--alpha-t", "1.2"], "--alpha-t"),
    ("cone.stl", ["--g", "-0.1"], "g must be"),
    ("cone.stl", ["--aoa", "5:-5:0"], "'5:-5:0'"),
    ("cone.stl", ["--aoa", "5:-5:1"], "'5:-5:1'"),
    ("cone.stl", ["--sideslip", "a:b"], "'a:b'"),
    ("cone.stl", ["--aoa", "nan"], "'nan'"),
    ("cone.stl", ["--sideslip", "0,inf"], "'0,inf'"),
    ("cone.stl", ["--model", "newton"], "'newton'"),
    ("cone.stl", ["--alpha-n", "0.5"], "--alpha-n"),
    ("cone.stl", ["--wall-model", "cll", "--alpha-n", "0.5", "--sigma-t", "0.5"], "--alpha-t"),
    ("cone.stl", ["--wall-model", "cll", "--alpha-n", "0.5", "--sigma-t", "2"], "--sigma-t"),
    ("cone.stl", ["--cg", "1,2"], "'1,2'"),
    ("cone.stl", ["--a-ref", "-1"], "--a-ref"),
])
def test_bad_input_exits_2_without_output(meshes, tmp_path, capsys, mesh, args, message):
    out = tmp_path / "db.csv"
    base = {"--alpha-t": "0.9", "--g": "0.9"}
    for k, v in zip(args[::2], args[1::2]):
        base[k] = v
    argv = ["aero", str(meshes / mesh)] + [x for kv in base.items() for x in kv] + ["--png", "--out", str(out)]
    assert main(argv) == 2
    assert message in capsys.readouterr().err
    assert not out.exists() and not out.with_suffix(".json").exists() and not out.with_suffix(".png").exists()
    assert list(tmp_path.iterdir()) == []  # no temporary files left behind either


def test_range_syntax():
    np.testing.assert_array_equal(parse_angles("-10:10:5", "x"), [-10, -5, 0, 5, 10])
    np.testing.assert_array_equal(parse_angles("10:-10:-10", "x"), [10, 0, -10])
    np.testing.assert_allclose(parse_angles("0:0.3:0.1", "x"), [0, 0.1, 0.2, 0.3])  # stop kept despite rounding
    np.testing.assert_array_equal(parse_angles("7", "x"), [7])
    np.testing.assert_array_equal(parse_angles("1, 2,3", "x"), [1, 2, 3])
    with pytest.raises(VleoInputError, match="1:2"):
        parse_angles("1:2", "x")
