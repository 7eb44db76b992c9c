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
  - "*.egg-info"
  - README.md
  - results

execute:
  execute_notebooks: cache
  timeout: 1800
  allow_errors: false

sphinx:
  config:
    nb_execution_raise_on_error: true
    nb_custom_formats:
      .py:
        - jupytext.reads
        - fmt: py:percent
