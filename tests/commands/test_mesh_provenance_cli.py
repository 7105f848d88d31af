"""Issue 41's mesh and provenance probes through the command line: every command that reads a body refuses a mesh
whose triangles are all degenerate with `vleo dsmc`'s message, warns about a millimetre file as `vleo dsmc` does,
and `vleo decay` refuses to scale an O-only DSMC result against the seven-species panel model, naming both."""
import json

import numpy as np
import pytest
import trimesh

from vleo.cli import main

SURFACE = ["--alpha-t", "0.95", "--g", "0.95"]
DECAY = ["--mass", "4", "--start-km", "230", "--solar", "moderate"]


def _argv(command, body, out):
    """argv of `command` on the mesh `body`, writing `out`."""
    if command == "dsmc":
        return ["dsmc", str(body), *SURFACE, "--particles", "5000", "--seed", "1", "--batches", "4", "--threads",
                "1", "--no-progress", "--out", str(out)]
    if command == "decay":
        return ["decay", "--body", str(body), *SURFACE, *DECAY, "--out", str(out)]
    return [command, str(body), *SURFACE, "--out", str(out)]


OUT = {"dsmc": "r.json", "aero": "db.csv", "stability": "s.json", "decay": "d.csv"}


@pytest.fixture(scope="module")
def meshes(tmp_path_factory):
    d = tmp_path_factory.mktemp("meshes")
    # watertight and consistently wound, but its four vertices lie on one line: no triangle has area
    v = np.array([[0, 0, 0], [0.1, 0, 0], [0.2, 0, 0], [0.3, 0, 0]], float)
    trimesh.Trimesh(v, [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]], process=False).export(d / "flat.stl")
    mm = trimesh.creation.box([500.0, 200.0, 200.0])  # a 0.5 m box written in millimetres
    mm.apply_translation([250.0, 0.0, 0.0])
    mm.export(d / "mm.stl")
    box = trimesh.creation.box([0.5, 0.2, 0.2])
    box.apply_translation([0.25, 0.0, 0.0])
    box.export(d / "box.stl")
    return d


def _error_line(err: str, command: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"vleo {command}: error: "), err
    return lines[0].removeprefix(f"vleo {command}: error: ")


def test_all_degenerate_mesh_is_refused_by_every_command_with_one_message(meshes, tmp_path, capsys):
    messages = set()
    for command in ("dsmc", "aero", "stability", "decay"):
        out_dir = tmp_path / command
        out_dir.mkdir()
        assert main(_argv(command, meshes / "flat.stl", out_dir / OUT[command])) == 2, command
        messages.add(_error_line(capsys.readouterr().err, command))
        assert list(out_dir.iterdir()) == [], command
    assert len(messages) == 1, messages
    assert "all its 4 triangles are degenerate (zero area)" in messages.pop()


def test_decay_panel_mesh_gets_the_same_refusal(meshes, tmp_path, capsys):
    res = tmp_path / "r.json"
    assert main(_argv("dsmc", meshes / "box.stl", res)) == 0
    capsys.readouterr()
    out = tmp_path / "d" / "d.csv"
    out.parent.mkdir()
    assert main(["decay", "--body", str(res), "--panel-mesh", str(meshes / "flat.stl"), *DECAY, "--out",
                 str(out)]) == 2
    assert "all its 4 triangles are degenerate (zero area)" in _error_line(capsys.readouterr().err, "decay")
    assert list(out.parent.iterdir()) == []


def test_millimetre_mesh_is_warned_about_in_every_command_as_in_dsmc(meshes, tmp_path, capsys):
    """There is no unit option on these commands (the study's custom_bodies has `units`): a 500 m body runs, and
    each command gives the same warning on stderr and in its JSON."""
    warned = {}
    for command in ("dsmc", "aero", "stability", "decay"):
        out = tmp_path / OUT[command]
        assert main(_argv(command, meshes / "mm.stl", out)) == 0, command
        err = [line for line in capsys.readouterr().err.splitlines() if line.startswith("warning: ")]
        assert len(err) == 1, (command, err)
        meta = json.loads(out.with_suffix(".json").read_text())
        recorded = meta["body"]["warnings"] if command == "decay" else meta["warnings"]
        assert recorded == [err[0].removeprefix("warning: ")], command
        warned[command] = recorded[0]
    assert len(set(warned.values())) == 1, warned
    assert "500 m" in warned["dsmc"] and "is it in mm" in warned["dsmc"]


@pytest.fixture(scope="module")
def results(meshes, tmp_path_factory):
    """`vleo dsmc` results on the box: O only and the seven species of the paper's 350 km free stream."""
    d = tmp_path_factory.mktemp("results")
    out = {}
    for name, extra in (("o_only", ["--species", "O"]), ("all", [])):
        out[name] = d / f"{name}.json"
        assert main(_argv("dsmc", meshes / "box.stl", out[name]) + extra) == 0
    return out


def test_o_only_result_is_not_scaled_against_the_seven_species_panel_model(meshes, results, tmp_path, capsys):
    capsys.readouterr()
    out = tmp_path / "d" / "d.csv"
    out.parent.mkdir()
    panel = ["--panel-mesh", str(meshes / "box.stl")]
    assert main(["decay", "--body", str(results["o_only"]), *panel, *DECAY, "--out", str(out)]) == 2
    msg = _error_line(capsys.readouterr().err, "decay")
    assert "o_only.json" in msg and "species O," in msg and "O,N2,He,N,O2,H,Ar" in msg
    assert "the paper's 350 km free stream" in msg
    # an --atmosphere of the seven species: the message names that file
    atm = tmp_path / "atm.json"
    assert main(["atmosphere", "--out", str(atm)]) == 0
    capsys.readouterr()
    assert main(["decay", "--body", str(results["o_only"]), *panel, "--atmosphere", str(atm), *DECAY, "--out",
                 str(out)]) == 2
    msg = _error_line(capsys.readouterr().err, "decay")
    assert "o_only.json" in msg and f"--atmosphere {str(atm)!r}" in msg and "O,N2,He,N,O2,H,Ar" in msg
    assert list(out.parent.iterdir()) == []
    # the result of the seven species is scaled as before
    assert main(["decay", "--body", str(results["all"]), *panel, *DECAY, "--out", str(out)]) == 0
    meta = json.loads(out.with_suffix(".json").read_text())["body"]
    assert meta["panel"] == "aero" and meta["scale"] > 0
