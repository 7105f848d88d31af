"""`snakemake -n` on a config file that must not be loaded (an alias bomb, a key given twice): the Snakefile's
first call (vleo.runtime.config_check.check_config_files) stops it with exit code 2 and a message naming the
file, before Snakemake merges the default config into it. Run under a memory limit and a timeout, so that a
check that let the bomb through cannot take the machine down."""
import resource
import subprocess
import sys

import pytest
from workflow_study import copy_study

sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parents[1] / "runtime"))
from test_config_files import bomb  # noqa: E402

LIMIT_BYTES = 1536 * 2**20  # snakemake -n needs ~150 MB; the bomb, expanded, needs > 1 GB (1e9 values)


def _limited():
    resource.setrlimit(resource.RLIMIT_AS, (LIMIT_BYTES, LIMIT_BYTES))


@pytest.mark.parametrize("name, text, needle", [
    ("bomb.yaml", bomb(levels=9), "through YAML aliases"),
    ("twice.yaml", "dsmc:\n  batches: 8\ndsmc:\n  batches: 16\n", "key 'dsmc' is given twice (lines 1 and 3)"),
])
def test_dry_run_refuses_config_file(tmp_path, name, text, needle):
    work = copy_study(tmp_path / "study")
    bad = tmp_path / name
    bad.write_text(text)
    res = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--configfile", "config/test.yaml", str(bad)],
                         cwd=work, capture_output=True, text=True, timeout=120, preexec_fn=_limited)
    out = res.stdout + res.stderr
    assert res.returncode == 2, out[-2000:]
    assert str(bad) in out and needle in out, out[-2000:]
    assert not (work / "results").exists()


def test_default_config_checked_too(tmp_path):
    """The default config/config.yaml (read by the Snakefile's `configfile:`) is checked like the others."""
    work = copy_study(tmp_path / "study")
    cfg = work / "config/config.yaml"
    cfg.write_text(cfg.read_text() + "\n" + bomb(levels=9, mapping=True).replace("a", "zz_a").replace("bomb", "zz_bomb"))
    res = subprocess.run([sys.executable, "-m", "snakemake", "-n"], cwd=work, capture_output=True, text=True,
                         timeout=120, preexec_fn=_limited)
    out = res.stdout + res.stderr
    assert res.returncode == 2 and "config/config.yaml" in out and "alias" in out, out[-2000:]
