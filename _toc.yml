# The book's table of contents (Jupyter Book 1). The source root is book/: the build
# command is `jupyter-book build book`, which reads this file through the symlink
# book/_toc.yml, so every path below is relative to book/ (book/notebooks is a symlink
# to the chapters in notebooks/). This is the only copy; edit it here.
format: jb-book
root: intro
parts:
  - caption: Results
    chapters:
      - file: notebooks/06_results_summary
  - caption: Model and method
    chapters:
      - file: model
      - file: notebooks/01_network
      - file: notebooks/02_memory
  - caption: Prediction
    chapters:
      - file: notebooks/03_vn_vs_nonvn
      - file: notebooks/04_long_horizon
      - file: notebooks/05_tuning
  - caption: Beyond the paper
    chapters:
      - file: notebooks/09_baselines
      - file: notebooks/07_open_questions
      - file: notebooks/11_other_systems
      - file: notebooks/08_departures
      - file: notebooks/10_large_networks
  - caption: Reproducibility
    chapters:
      - file: reproduction
      - file: bibliography
  - caption: Reference
    chapters:
      - file: api
