# sinscli — every command a user or CI needs. The virtual environment is built here, from
# pyproject.toml, so a fresh machine needs only Python >= 3.11, pip and make.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
SINS   := $(BIN)/sinscli
RUNS   := runs/thesis

.PHONY: all test test-all lint reproduce bench clean venv
all: test

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

venv: $(STAMP)

# `make test` = lint, then the fast tier: unit and contract tests, two at a time (pytest-xdist;
# a test file stays on one worker, so its module fixtures are built once).
# `make test-all` (and CI, .ci/run) = lint, then every test: also the `slow` ones, which
# start processes, send signals, start Dask clusters or take seconds (tests/conftest.py).
PYTEST := $(BIN)/python -m pytest -q -n 2 --dist loadfile
test: lint
	$(PYTEST) -m "not slow"

test-all: lint
	$(PYTEST)

lint: $(STAMP)
	$(BIN)/ruff check .

bench: $(STAMP)
	$(BIN)/python benchmarks/run.py

# `make reproduce` rebuilds every thesis artefact that is out of date, then the report.
include reproduce.mk
reproduce: $(STAMP) reproduce-all

clean:
	rm -rf $(VENV) $(RUNS) .pytest_cache .hypothesis build *.egg-info
