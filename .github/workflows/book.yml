# Build the book (quick profile) and publish it to GitHub Pages on every push to main.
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
    timeout-minutes: 90
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: Tests (unit tests and chapters under nbmake)
        run: make test
      - name: Build the book
        run: make book PROFILE=quick
      - name: Keep the results
        uses: actions/upload-artifact@v4
        with:
          name: results-quick
          path: results/quick
      - uses: actions/upload-pages-artifact@v3
        with:
          path: _build/quick/_build/html

  deploy:
    needs: build
    runs-on: ubuntu-latest
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - id: deployment
        uses: actions/deploy-pages@v4
