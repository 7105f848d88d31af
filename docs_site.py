"""MkDocs hooks of the documentation site (mkdocs.yml `hooks:`): `mkdocs build --strict` in .ci/lint.

Three things the Markdown on GitHub does not need and the site does:

1. The API reference: one page per package of src/vleo (api/<package>.md), found in the source tree at every
   build, so that a package added later gets its page and its nav entry without anyone editing a list.
2. Pages whose Markdown lives outside docs/ (README.md as the home page, config/README.md, benchmarks/README.md):
   read from their files at build time, so there is one copy of each.
3. Links: the Markdown is written for GitHub, relative to each file (`../config/README.md` from docs/,
   `docs/speed.md` from README.md). A link to a file that is a page of the site is pointed at that page; a link to
   another file of the repository (source, results/) becomes its path in code, since the site holds no copy; a link
   to a file that does not exist is left alone, so that strict mode fails on it as on any broken link in docs/.
"""

from __future__ import annotations

import posixpath
import re
from pathlib import Path

from mkdocs.structure.files import File, InclusionLevel

ROOT = Path(__file__).resolve().parent
PACKAGE_DIR = ROOT / "src" / "vleo"
API_DIR = "api"

# repository path of a Markdown file outside docs/ -> its page in the site
OUTSIDE_PAGES = {
    "README.md": "index.md",
    "config/README.md": "config.md",
    "benchmarks/README.md": "benchmark_scripts.md",
    "CHANGELOG.md": "changelog.md",
}

# [text](target) and ![alt](target); the target up to whitespace or ')' (a title after it is kept)
LINK = re.compile(r"(!?\[[^\]]*\])\(([^)\s]+)([^)]*)\)")


def packages() -> list[str]:
    """Dotted names of vleo and every package below it (a directory with __init__.py), sorted."""
    found = [".".join(("vleo", *p.parent.relative_to(PACKAGE_DIR).parts)) for p in PACKAGE_DIR.rglob("__init__.py")]
    return sorted(found)


def modules_of(package: str) -> list[str]:
    """Dotted names of the package's own public modules (not `_private.py`, not its subpackages: they have their
    own pages)."""
    directory = PACKAGE_DIR.joinpath(*package.split(".")[1:])
    return [f"{package}.{p.stem}" for p in sorted(directory.glob("*.py")) if not p.name.startswith("_")]


def api_page(package: str) -> str:
    """Markdown of one package's page: the package's docstring, then each module's members."""
    blocks = [f"# `{package}`", "", f"::: {package}", "    options:", "      show_root_heading: false",
              "      members: false", ""]
    for module in modules_of(package):
        blocks += [f"::: {module}", ""]
    return "\n".join(blocks)


def api_path(package: str) -> str:
    return f"{API_DIR}/{package}.md"


def on_config(config):
    """Append the API reference to the nav: one entry per package, in the order of packages()."""
    if config.nav is not None:
        config.nav.append({"API reference": [{package: api_path(package)} for package in packages()]})
    return config


def on_files(files, config):
    """Add the generated API pages and the pages whose Markdown lives outside docs/."""
    for package in packages():
        files.append(File.generated(config, api_path(package), content=api_page(package)))
    for source, page in OUTSIDE_PAGES.items():
        path = ROOT / source
        if path.is_file():
            files.append(File.generated(config, page, abs_src_path=str(path), inclusion=InclusionLevel.INCLUDED))
    return files


def repository_path(page_uri: str) -> str:
    """The repository path of the Markdown behind a page of the site."""
    for source, page in OUTSIDE_PAGES.items():
        if page == page_uri:
            return source
    return f"docs/{page_uri}"


def site_target(target: str, page_uri: str) -> str | None:
    """Where a relative link of a page points in the site: a path relative to the page, '' for a file of the
    repository that is no page of the site, or None to leave the link as written.

    `target` is relative to the page's Markdown file in the repository."""
    if re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith(("#", "/")):
        return None  # URL, mail, anchor in the page, absolute path: MkDocs checks what it can
    path, _, anchor = target.partition("#")
    repo_path = posixpath.normpath(posixpath.join(posixpath.dirname(repository_path(page_uri)), path))
    if repo_path.startswith("../") or not (ROOT / repo_path).exists():
        return None  # outside the repository or missing: a broken link, strict mode reports it
    if repo_path in OUTSIDE_PAGES:
        site_path = OUTSIDE_PAGES[repo_path]
    elif repo_path.startswith("docs/"):
        site_path = repo_path.removeprefix("docs/")
    else:
        return ""
    return posixpath.relpath(site_path, posixpath.dirname(page_uri) or ".") + (f"#{anchor}" if anchor else "")


def rewrite_links(markdown: str, page_uri: str) -> str:
    """Every link outside fenced code blocks pointed where site_target() says; a link to a file that is no page
    becomes its text followed by the file's repository path."""

    def replace(m):
        label, target, title = m.groups()
        new = site_target(target, page_uri)
        if new is None:
            return m.group(0)
        if new:
            return f"{label}({new}{title})"
        path = target.partition("#")[0]
        repo_path = posixpath.normpath(posixpath.join(posixpath.dirname(repository_path(page_uri)), path))
        text = label.lstrip("!")[1:-1]
        return text if text.strip("`") == repo_path else f"{text} (`{repo_path}`)"

    out, fence = [], None
    for block in re.split(r"(^(?:```|~~~).*$)", markdown, flags=re.MULTILINE):
        opening = block[:3] if block.startswith(("```", "~~~")) else None
        if opening is None:
            block = LINK.sub(replace, block) if fence is None else block
        elif fence is None:
            fence = opening
        elif opening == fence:
            fence = None
        out.append(block)
    return "".join(out)


def on_page_markdown(markdown, page, config, files):
    return rewrite_links(markdown, page.file.src_uri)
