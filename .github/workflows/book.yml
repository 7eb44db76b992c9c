# Build the book in the paper profile (the paper's protocol: 50 Optuna trials per study,
# 10 evaluation realisations, T = 500) and publish it to GitHub Pages on every push to
# main. The results are cached under a key made from the package's source, so a push
# that changes only prose rebuilds the chapters from the cached results; a change to the
# package recomputes everything. The timeout: `nwnbook reproduce --profile paper` took
# 60.3 min from scratch on 2 cores (studies/results/2026-12-16-paper-profile-2.md; the
# bounded objective's 500-step tuning runs add ~10 %), the tests ~6 min, the chapters
# 3.5 min from those results (chapter 7's network-size and readout runs included), and
# chapter 8's factor studies at the paper budget ~30 min (8 realisations x 2 windows per
# level, 12 levels): ~110 min. `nwnbook beyond --profile paper` (the open questions:
# non-VN tuned at 250-5,000 nodes, readout selection, every method tuned on five
# series; 12 trials per study, 10 realisations) adds an estimated ~3 h, scaled from the
# quick profile's 22 min (2026-12-17): ~5 h in all, so the timeout is GitHub's
# maximum. Hosted runners with more cores take less.
name: book

on:
  push:
    branches: [main]
  workflow_dispatch:

permissions:
  contents: read
  pages: write
  id-token: write

concurrency:
  group: pages
  cancel-in-progress: true

jobs:
  build:
    runs-on: ubuntu-latest
    timeout-minutes: 360
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: Results of an earlier build of the same package source
        uses: actions/cache@v4
        with:
          path: results/paper
          key: results-paper-${{ hashFiles('nwnbook/**/*.py', 'pyproject.toml') }}
      - name: Tests (unit tests and chapters under nbmake)
        run: make test
      - name: Build the book (paper profile)
        run: make book PROFILE=paper
      - name: Keep the results
        uses: actions/upload-artifact@v4
        with:
          name: results-paper
          path: results/paper
      - uses: actions/upload-pages-artifact@v3
        with:
          path: _build/paper/_build/html

  deploy:
    needs: build
    runs-on: ubuntu-latest
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - id: deployment
        uses: actions/deploy-pages@v4
