"""The documentation site (mkdocs.yml, docs_site.py) builds with warnings as errors, with one API page per package
of src/vleo, and its link rewriting points GitHub-relative links at the site without hiding broken ones."""

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

spec = importlib.util.spec_from_file_location("docs_site", ROOT / "docs_site.py")
docs_site = importlib.util.module_from_spec(spec)
spec.loader.exec_module(docs_site)


def tree_packages() -> list[str]:
    """Every package of src/vleo, read from the tree here (not through docs_site)."""
    src = ROOT / "src"
    return sorted(".".join(p.parent.relative_to(src).parts) for p in (src / "vleo").rglob("__init__.py"))


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    out = tmp_path_factory.mktemp("site")
    run = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(out)],
                         cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr[-4000:]
    return out


def test_every_package_has_an_api_page_with_its_modules(site):
    packages = tree_packages()
    assert "vleo.dsmc" in packages and "vleo" in packages
    for package in packages:
        page = site / "api" / package / "index.html"
        assert page.is_file(), f"no API page for {package}"
        html = page.read_text()
        directory = ROOT / "src" / Path(*package.split("."))
        for module in directory.glob("*.py"):
            if not module.name.startswith("_"):
                assert f'id="{package}.{module.stem}"' in html, f"{package}.{module.stem} missing from its page"


def test_pages_from_outside_docs_are_in_the_site(site):
    assert (site / "index.html").is_file()  # README.md
    assert (site / "config" / "index.html").is_file()  # config/README.md
    for md in (ROOT / "docs").glob("*.md"):
        assert (site / md.stem / "index.html").is_file(), md.name


def test_links_are_pointed_at_pages_and_broken_ones_left_for_strict_mode():
    rewrite = docs_site.rewrite_links
    assert rewrite("[s](docs/speed.md#where)", "index.md") == "[s](speed.md#where)"
    assert rewrite("![f](docs/img/lifetime_change.png)", "index.md") == "![f](img/lifetime_change.png)"
    assert rewrite("[keys](../config/README.md)", "dsmc.md") == "[keys](config.md)"
    assert rewrite("[the kernel](../src/vleo/walls/maxwell_kernel.py)", "dsmc.md") == "the kernel (`src/vleo/walls/maxwell_kernel.py`)"
    assert rewrite("[`src/vleo/io.py`](../src/vleo/io.py)", "dsmc.md") == "`src/vleo/io.py`"
    for broken in ("[x](no_such_page.md)", "[x](../no_such_file.py)", "[x](../../outside.md)"):
        assert rewrite(broken, "dsmc.md") == broken
    fenced = "```\n[s](docs/speed.md)\n```\n"
    assert rewrite(fenced, "index.md") == fenced
    assert rewrite("[u](https://example.org/a.md) [a](#here)", "index.md") == "[u](https://example.org/a.md) [a](#here)"
