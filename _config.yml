# Jupyter Book 1 configuration (root-level layout: build with `jupyter-book build .`,
# which `make book` runs). Pinned jupyter-book>=1.0.4,<2: version 2 builds no HTML here.
title: "nwnbook: autonomous chaotic prediction with a nanowire network"
author: nwnbook developers
copyright: "2026"
only_build_toc_files: true
exclude_patterns:
  - _build
  - .*
  - "**/.*"
  - notebooks/*.ipynb
  - nwnbook
  - tests
  - benchmarks
  - studies
  - "*.egg-info"
  - README.md
  - results

# Every chapter is executed when the book is built. The cache keys on code cells only
# (not on the package or NWNBOOK_PROFILE), so each profile builds into its own
# _build/<profile> folder (Makefile) and CI builds from a clean clone.
execute:
  execute_notebooks: cache
  timeout: 3600
  allow_errors: false
  stderr_output: show

bibtex_bibfiles:
  - book/references.bib

repository:
  url: https://github.com/nwnbook/nwnbook
  branch: main

html:
  use_repository_button: true
  use_issues_button: true

sphinx:
  extra_extensions:
    - sphinxcontrib.bibtex
  config:
    bibtex_reference_style: author_year
    nb_execution_raise_on_error: true
    nb_merge_streams: true
    nb_render_markdown_format: myst
    numfig: true
    nb_custom_formats:
      .py:
        - jupytext.reads
        - fmt: py:percent
