# Jupyter Book 1 configuration, the only copy. The book's source root is book/: build
# with `jupyter-book build book` (what `make book` runs, into _build/<profile>), which
# reads this file and _toc.yml through the symlinks book/_config.yml and book/_toc.yml.
# So every path here (exclude_patterns, bibtex_bibfiles, local_extensions) and in
# _toc.yml is relative to book/; the chapters are book/notebooks, a symlink to
# notebooks/. Pinned jupyter-book>=1.0.4,<2: version 2 builds no HTML here.
title: "nwnbook: autonomous chaotic prediction with a nanowire network"
author: nwnbook developers
copyright: "2026"
# book/ holds only the book's pages, so every document in it is built and must be in a
# toctree (with -n -W a stray page fails the build). The API stubs that autosummary
# writes into book/api/ are not in _toc.yml but in the toctree of book/api.md.
only_build_toc_files: false
exclude_patterns:
  - _build
  - .*
  - "**/.*"
  - notebooks/*.ipynb  # the paired .ipynb that `make test` generates for nbmake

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
  - references.bib

repository:
  url: https://github.com/nwnbook/nwnbook
  path_to_book: book
  branch: main

html:
  use_repository_button: true
  use_issues_button: true

sphinx:
  extra_extensions:
    - sphinxcontrib.bibtex
    - sphinx.ext.autodoc
    - sphinx.ext.autosummary
    - sphinx.ext.napoleon
  local_extensions:
    # The API reference's adjustments of autosummary and napoleon (see its docstring).
    api_reference: ../tools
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
    # API reference (book/api.md): one page per module of the package, generated on
    # every build from the docstrings (numpydoc style, read by napoleon).
    autosummary_generate: true
    autosummary_imported_members: false
    autodoc_default_options:
      members: true
      show-inheritance: true
      ignore-module-all: true
    autodoc_member_order: bysource
    napoleon_google_docstring: false
    napoleon_numpy_docstring: true
    # numpydoc types are free text ("ndarray, shape (S, N)"): shown as written, not
    # turned into cross-references word by word.
    napoleon_use_param: false
    napoleon_use_rtype: false
    # Nitpicky (-n) checks every cross-reference, but the build has no network, so
    # intersphinx has no inventories and nothing outside the package can resolve.
    # Class references come mostly from annotations and numpydoc's free-text types
    # ("ndarray, shape (S, N)", cross-referenced word by word in Attributes sections):
    # only the fully qualified nwnbook ones are checked. Function, method, data and
    # attribute references are written by hand: all are checked except those into
    # other packages.
    nitpick_ignore_regex:
      - ["py:class", "(?!nwnbook\\.).*"]
      - ["py:.*", "(numpy|scipy|optuna|networkx|matplotlib|numba|tqdm|pathlib|collections|typing|argparse)(\\..*)?"]
    suppress_warnings:
      - myst.domains  # Jupyter Book's default
      # autosummary's module pages carry their own toctree (the package's sub-modules)
      - etoc.toctree
