# The documentation site: `mkdocs build --strict` (.ci/lint, tests/test_docs_site.py). The pages are docs/*.md,
# README.md (home), config/README.md and benchmarks/README.md; docs_site.py adds the API reference (one page per
# package of src/vleo, found at build time) and points the GitHub-relative links at the site's pages.
site_name: vleo
site_description: Low-drag satellite geometries for Very Low Earth Orbit
docs_dir: docs
theme:
  name: readthedocs
  navigation_depth: 2
hooks:
  - docs_site.py
validation:
  # every link and anchor inside the site is checked; links outside it are rewritten by docs_site.py
  nav:
    omitted_files: warn
    not_found: warn
    absolute_links: warn
  links:
    not_found: warn
    absolute_links: warn
    unrecognized_links: warn
    anchors: warn
markdown_extensions:
  - toc:
      permalink: true
  - tables
  - attr_list
  - admonition
  - pymdownx.superfences
  - pymdownx.arithmatex:
      generic: true
extra_javascript:
  # $...$ and $$...$$ through pymdownx.arithmatex; MathJax 3 typesets them in the browser
  - https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          # this tree's source, not whatever vleo the environment has installed
          paths: [src]
          options:
            # the docstrings are free prose (backticks, lists), not Google/NumPy sections: rendered as Markdown
            docstring_style: null
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            heading_level: 2
            members_order: source
            show_if_no_docstring: false
            show_signature_annotations: true
            separate_signature: true
nav:
  - Home: index.md
  - Using vleo:
      - workflow.md
      - cli.md
      - Configuration keys: config.md
  - Design and reproduction:
      - design.md
      - reproduction.md
      - geometry.md
      - optimiser.md
      - freeform.md
      - user_bodies.md
      - appendages.md
  - Models:
      - dsmc.md
      - cll.md
      - aero.md
      - stability.md
      - orbit.md
      - uncertainty.md
  - Speed:
      - speed.md
      - benchmarks.md
      - Benchmark scripts: benchmark_scripts.md
  - Contributing: contributing.md
  - Changelog: changelog.md
