"""`vleo dsmc` contract (docs/design.md, file contract 2): JSON keys, optional outputs, bad input -> exit 2 and no output."""

import json

import numpy as np
import pytest
import trimesh

from vleo.cli import main


@pytest.fixture(scope="module")
def stl(tmp_path_factory):
    d = tmp_path_factory.mktemp("mesh")
    body = trimesh.creation.cylinder(radius=0.05, height=0.5, sections=32)
    body.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
    body.apply_translation([0.25, 0, 0])
    body.export(d / "body.stl")
    open_box = trimesh.creation.box([0.1, 0.1, 0.1])
    open_box.update_faces(np.arange(len(open_box.faces) - 2))
    open_box.export(d / "open.stl")
    return d


def test_dsmc_cli_writes_contract_json(stl, tmp_path):
    out = tmp_path / "r.json"
    rc = main(["dsmc", str(stl / "body.stl"), "--alpha-t", "0.95", "--g", "0.95", "--particles", "64000",
               "--seed", "1", "--threads", "1", "--no-progress", "--surface-out", str(tmp_path / "s.csv"),
               "--profile-out", str(tmp_path / "p.csv"), "--out", str(out)])
    assert rc == 0
    r = json.loads(out.read_text())
    for key in ("drag_N", "drag_stderr_N", "lift_N", "cd", "cd_stderr", "a_ref_m2", "n_particles", "wall_s",
                "lift_stderr_N", "force_N", "moment_Nm", "cda_m2", "knudsen", "hits", "species", "alpha_t", "g",
                "aoa_deg", "seed", "threads", "reflection_cap_hits", "speed_conservation"):
        assert key in r, key
    assert r["n_particles"] == 64000 and r["threads"] == 1 and len(r["species"]) == 7
    assert 0 < r["drag_stderr_N"] < 0.05 * r["drag_N"]
    surf = np.genfromtxt(tmp_path / "s.csv", delimiter=",", names=True)
    assert surf["fx_N"].sum() == pytest.approx(r["force_N"][0], rel=1e-9)
    prof = np.genfromtxt(tmp_path / "p.csv", delimiter=",", names=True)
    assert prof["drag_N"].sum() == pytest.approx(r["drag_N"], rel=1e-9)
    front = prof["fd_per_area_Pa"][0]
    assert 0 < prof["fd_per_area_stderr_Pa"][0] < 0.1 * front  # batch error bars of F_d/A
    assert prof["area_m2"].sum() == pytest.approx(trimesh.load_mesh(stl / "body.stl").area, rel=1e-9)
    assert prof["area_m2"][0] > prof["area_m2"][1]  # the front slice holds the nose disc


# The keys of `vleo dsmc`'s JSON before the provenance keys (issue 41), in their order: a reader of those results
# must read every later one (docs/dsmc.md: keys are only appended)
EARLIER_KEYS = [
    "drag_N", "drag_stderr_N", "lift_N", "lift_stderr_N", "force_N", "force_stderr_N", "moment_Nm",
    "moment_stderr_Nm", "moment_point_m", "cd", "cd_stderr", "cl", "cda_m2", "cda_stderr_m2", "a_ref_m2", "heat_W",
    "n_particles", "batches", "seed", "threads", "alpha_t", "g", "wall_temperature_K", "aoa_deg", "species",
    "species_drag_N", "knudsen", "mean_free_path_m", "length_m", "hits", "reflection_cap", "reflection_cap_hits",
    "leaked_particles", "lost_particles", "max_rel_speed_change", "injection", "wall_s", "trace_s", "n_triangles",
    "convex_shortcut", "speed_conservation", "sideslip_deg", "side_N", "side_stderr_N", "cs", "wall_model",
    "alpha_n", "sigma_t", "variance_reduction"]


def test_json_keys_only_grow(stl, tmp_path):
    """The earlier keys first, in their order and with their meaning (species: the list flown), then the provenance
    keys, then what the command adds (the mesh, the paths it wrote, the warnings)."""
    out = tmp_path / "r.json"
    assert main(["dsmc", str(stl / "body.stl"), "--alpha-t", "0.95", "--g", "0.95", "--particles", "20000",
                 "--seed", "1", "--species", "O,N2", "--threads", "1", "--no-progress", "--profile-out",
                 str(tmp_path / "p.csv"), "--out", str(out)]) == 0
    r = json.loads(out.read_text())
    assert list(r) == EARLIER_KEYS + ["atmosphere", "units", "mesh", "profile_out", "warnings"]
    assert r["species"] == ["O", "N2"] and list(r["atmosphere"]["number_density_m3"]) == ["O", "N2"]
    assert r["units"]["mesh"] == "m" and r["units"]["force"] == "N"
    assert r["cda_m2"] == pytest.approx(r["cd"] * r["a_ref_m2"], rel=1e-12)


def test_species_and_a_ref_options(stl, tmp_path):
    out = tmp_path / "r.json"
    assert main(["dsmc", str(stl / "body.stl"), "--alpha-t", "1", "--g", "1", "--particles", "20000",
                 "--seed", "2", "--species", "O,N2", "--a-ref", "7.9e-3", "--aoa", "5", "--threads", "1",
                 "--no-progress", "--out", str(out)]) == 0
    r = json.loads(out.read_text())
    assert r["species"] == ["O", "N2"] and r["a_ref_m2"] == 7.9e-3 and r["aoa_deg"] == 5.0


@pytest.mark.parametrize("mesh,args,message", [
    ("body.stl", ["--alpha-t", "1.2"], "--alpha-t must be in [0, 1], got 1.2"),
    ("body.stl", ["--g", "-0.1"], "--g must be"),
    ("body.stl", ["--particles", "0"], "particles"),
    ("missing.stl", [], "does not exist"),
])
def test_bad_input_exits_nonzero_without_output(stl, tmp_path, capsys, mesh, args, message):
    out = tmp_path / "r.json"
    base = {"--alpha-t": "0.9", "--g": "0.9", "--particles": "10000", "--seed": "0"}
    for k, v in zip(args[::2], args[1::2]):
        base[k] = v
    argv = ["dsmc", str(stl / mesh)] + [x for kv in base.items() for x in kv] + ["--no-progress", "--out", str(out)]
    assert main(argv) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()
