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

test: $(VENV)/.stamp-test
	$(BIN)/ruff check nwnbook tests benchmarks studies
	$(BIN)/python -m pytest

lint: $(VENV)/.stamp-test
	$(BIN)/ruff check nwnbook tests benchmarks studies

book: $(VENV)/.stamp-book
	NWNBOOK_PROFILE=$(PROFILE) $(BIN)/jupyter-book build . --path-output $(BOOK_OUT) -n -W --keep-going
	@test -f $(BOOK_OUT)/_build/html/index.html || { echo "book build produced no $(BOOK_OUT)/_build/html/index.html" >&2; exit 1; }
	@echo "book: $(BOOK_OUT)/_build/html/index.html"

bench: $(VENV)/.stamp-test
	$(BIN)/nwnbook bench

# Regenerate constraints.txt from the current environment (after a deliberate upgrade).
constraints: $(VENV)/.stamp-test $(VENV)/.stamp-book
	$(PIP) freeze --exclude-editable | grep -v '^nwnbook' > constraints.txt

clean:
	rm -rf _build .pytest_cache .ruff_cache
