"""decay_table, the plot, `vleo lifetime` and its bad-input contract."""

import json

import numpy as np
import pytest

from vleo.cli import main
from vleo.errors import VleoInputError
from vleo.orbit import ConstantCdA, decay, decay_table
from vleo.plots.orbit import plot_decay


def test_decay_table_columns_and_reference():
    bodies = {("reference", 0.95, 0.95): (ConstantCdA(4 / 133.7), 4.0),
              ("opt", 0.95, 0.95): (ConstantCdA(4 / 151.0), 4.0)}
    df = decay_table(bodies, scenarios=("high",), start_kms=(300.0,), reference="reference")
    for col in ("body", "alpha_t", "g", "scenario", "start_km", "reentry_km", "lifetime_d", "dlifetime_pct"):
        assert col in df.columns
    ref = df[df.body == "reference"].iloc[0]
    opt = df[df.body == "opt"].iloc[0]
    assert ref.dlifetime_pct == 0.0 and ref.alpha_t == 0.95
    # constant C_D A: lifetime ~ beta (not exactly: the longer decay sees a different season)
    assert opt.dlifetime_pct == pytest.approx(100 * (151.0 / 133.7 - 1), rel=0.02)
    with pytest.raises(VleoInputError, match="reference body"):
        decay_table(bodies, scenarios=("high",), start_kms=(300.0,), reference="nope")


def test_plot(tmp_path):
    res = decay(ConstantCdA(4 / 133.7), 4.0, 300.0, "high")
    fig = plot_decay({"ref": res}, tmp_path / "d.png")
    assert (tmp_path / "d.png").stat().st_size > 1000 and fig.axes[0].get_xlabel().startswith("time")


@pytest.fixture
def result_json(tmp_path):
    p = tmp_path / "res.json"
    p.write_text(json.dumps({"cda_m2": 4 / 133.7, "alpha_t": 0.95, "g": 0.95}))
    return p


def test_cli_writes_curve_sidecar_png(tmp_path, result_json):
    out = tmp_path / "o" / "decay.csv"
    rc = main(["decay", "--mass", "4", "--body", str(result_json), "--start-km", "300", "--solar", "high",
               "--start-date", "2025-01-01", "--out", str(out), "--png"])
    assert rc == 0
    import pandas as pd

    df = pd.read_csv(out)
    assert {"t_d", "altitude_km", "density_kg_m3", "cda_m2"} <= set(df.columns)
    side = json.loads(out.with_suffix(".json").read_text())
    assert side["lifetime_d"] == pytest.approx(df.t_d.iloc[-1]) and side["inputs"]["scenario"] == "high"
    assert side["body"]["alpha_t"] == 0.95
    assert out.with_suffix(".png").exists()


def test_lifetime_is_the_former_name_of_decay(tmp_path, result_json, capsys):
    """`vleo lifetime` (an alias for one release) writes what `vleo decay` writes, and says it is the old name."""
    args = ["--mass", "4", "--body", str(result_json), "--start-km", "250", "--solar", "high",
            "--start-date", "2025-01-01"]
    assert main(["decay", *args, "--out", str(tmp_path / "new.csv")]) == 0
    assert "now `vleo decay`" not in capsys.readouterr().err
    assert main(["lifetime", *args, "--out", str(tmp_path / "old.csv")]) == 0
    assert "now `vleo decay`" in capsys.readouterr().err
    assert (tmp_path / "old.csv").read_bytes() == (tmp_path / "new.csv").read_bytes()


@pytest.mark.parametrize("args, word", [
    (["--start-km", "100"], "100"),
    (["--start-km", "1200"], "1200"),
    (["--mass", "-4"], "-4"),
    (["--mass", "nan"], "nan"),
    (["--solar", "medium"], "medium"),
    (["--solar", "cycle", "--start-date", "2050-01-01"], "2050-01-01"),
    (["--start-date", "yesterday"], "yesterday"),
    (["--inclination-deg", "inf"], "inf"),
    (["--reentry-km", "nan"], "nan"),
    (["--alpha-t", "0.5"], "0.5"),
])
def test_cli_bad_input_exit_2_no_output(tmp_path, result_json, capsys, args, word):
    out = tmp_path / "decay.csv"
    base = {"--mass": "4", "--start-km": "300", "--solar": "high"}
    for k, v in zip(args[::2], args[1::2]):
        base[k] = v
    argv = ["lifetime", "--body", str(result_json), "--out", str(out)] + [x for kv in base.items() for x in kv]
    assert main(argv) == 2
    assert word in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == [result_json]


def test_cli_mesh_body(tmp_path):
    from vleo.geometry.build import reference_body

    mesh, _ = reference_body()
    stl = tmp_path / "ref.stl"
    mesh.export(stl)
    out = tmp_path / "d.csv"
    assert main(["lifetime", "--mass", "4", "--body", str(stl), "--start-km", "250", "--solar", "high",
                 "--out", str(out)]) == 2  # a mesh needs alpha_t and g
    assert not out.exists()
    assert main(["lifetime", "--mass", "4", "--body", str(stl), "--alpha-t", "0.95", "--g", "0.95",
                 "--start-km", "250", "--solar", "high", "--out", str(out)]) == 0
    cda = np.loadtxt(out, delimiter=",", skiprows=1, usecols=5)
    assert cda.std() > 0  # the panel model's C_D A follows the composition on the way down
