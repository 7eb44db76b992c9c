# Two entry points (see README): `make book` builds the book, `make test` runs the tests.
# Each creates or updates the virtual environment .venv from pyproject.toml pinned by
# constraints.txt, so a fresh clone needs nothing but Python >= 3.11 and the package index.

PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
PIP    := $(BIN)/python -m pip
PROFILE ?= quick
BOOK_OUT := _build/$(PROFILE)

# One BLAS thread per process: faster for these small dense solves (see benchmarks/).
export OPENBLAS_NUM_THREADS := 1
export OMP_NUM_THREADS := 1
export MKL_NUM_THREADS := 1

.PHONY: test book lint bench clean constraints

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(PIP) install --quiet --upgrade pip

$(VENV)/.stamp-test: pyproject.toml constraints.txt | $(BIN)/python
	$(PIP) install --quiet -c constraints.txt -e '.[test]'
	touch $@

$(VENV)/.stamp-book: pyproject.toml constraints.txt | $(BIN)/python
	$(PIP) install --quiet -c constraints.txt -e '.[book]'
	touch $@

CHAPTERS := $(wildcard notebooks/*.py)
RESULTS  := $(CURDIR)/results

# The tests include tests/test_book_build.py (`jupyter-book build book`, smoke profile),
# so they need the book's packages too.
test: $(VENV)/.stamp-test $(VENV)/.stamp-book
	$(BIN)/ruff check nwnbook tests benchmarks studies notebooks tools
	$(BIN)/python -m pytest
	$(BIN)/jupytext --to ipynb --quiet $(CHAPTERS)
	NWNBOOK_PROFILE=smoke NWNBOOK_RESULTS=$(RESULTS) $(BIN)/python -m pytest --nbmake -p no:cacheprovider $(CHAPTERS:.py=.ipynb)

lint: $(VENV)/.stamp-test
	$(BIN)/ruff check nwnbook tests benchmarks studies notebooks tools

# The results of the profile first (idempotent: reused when present, with progress bars
# here rather than inside the chapters): the protocol, then the studies of the paper's
# open questions; then every chapter is executed into the book.
# The book's source root is book/ (its _config.yml and _toc.yml link to the top-level
# ones); the site lands in _build/<profile>/_build/html.
book: $(VENV)/.stamp-book
	NWNBOOK_RESULTS=$(RESULTS) $(BIN)/nwnbook reproduce --profile $(PROFILE) --results $(RESULTS)
	NWNBOOK_RESULTS=$(RESULTS) $(BIN)/nwnbook beyond --profile $(PROFILE) --results $(RESULTS)
	NWNBOOK_PROFILE=$(PROFILE) NWNBOOK_RESULTS=$(RESULTS) $(BIN)/jupyter-book build book --path-output $(BOOK_OUT) -n -W --keep-going
	$(BIN)/python tools/check_site.py $(BOOK_OUT)/_build/html
	@echo "book: $(BOOK_OUT)/_build/html/index.html"

bench: $(VENV)/.stamp-test
	$(BIN)/nwnbook bench

# Regenerate constraints.txt from the current environment (after a deliberate upgrade).
constraints: $(VENV)/.stamp-test $(VENV)/.stamp-book
	$(PIP) freeze --exclude-editable | grep -v '^nwnbook' > constraints.txt

clean:
	rm -rf _build book/_build book/api .pytest_cache .ruff_cache
