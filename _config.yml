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

# Every chapter is executed on every build ("force"): the execution cache keys on code
# cells only, not on the results files the chapters read, so a cached page could show
# numbers older than its neighbours. The expensive part, `nwnbook reproduce`, is reused
# through results/<profile>/ instead. Each profile builds into its own _build/<profile>.
execute:
  execute_notebooks: force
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
