format: jb-book
root: book/intro
parts:
  - caption: Results
    chapters:
      - file: notebooks/06_results_summary
  - caption: Model and method
    chapters:
      - file: book/model
      - file: notebooks/01_network
      - file: notebooks/02_memory
  - caption: Prediction
    chapters:
      - file: notebooks/03_vn_vs_nonvn
      - file: notebooks/04_long_horizon
      - file: notebooks/05_tuning
  - caption: Beyond the paper
    chapters:
      - file: notebooks/07_open_questions
  - caption: Reproducibility
    chapters:
      - file: book/reproduction
      - file: book/bibliography
