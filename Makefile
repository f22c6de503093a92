# sinscli — every command a user or CI needs. The virtual environment is built here, from
# pyproject.toml, so a fresh machine needs only Python >= 3.11, pip and make.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
BASE   := $(VENV)/.installed-base
STAMP  := $(VENV)/.installed
SINS   := $(BIN)/sinscli
RUNS   := runs/thesis

.PHONY: all test test-all lint reproduce bench clean venv
all: test

# Two installs: $(BASE), the package and what its commands need (all `make reproduce`
# needs), and $(STAMP), with the test tools too (pytest, ruff, Dask, ...: the test extra).
# --no-compile: pip's byte-compiling of every installed module took 22 of 34 s; Python
# compiles (and caches) only the modules a command imports, once.
$(BASE): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --no-compile -e .
	touch $(BASE)

$(STAMP): $(BASE)
	$(BIN)/python -m pip install --quiet --no-compile -e '.[test]'
	touch $(STAMP)

# The kernels compiled ahead of time (sinscli/compiled): rebuilt when a kernel's source, the
# builder or the install changes, so that no command compiles on its first call. numba's
# ahead-of-time compiler needs a C compiler: without one (or if it fails) the commands run
# on numba's JIT, as before, and make says so instead of stopping.
KERNELS     := $(VENV)/.kernels
KERNEL_SRCS := sinscli/compiled/__init__.py sinscli/compiled/build.py sinscli/compiled/guard.py \
               sinscli/stream/prepare_kernels.py sinscli/integrators/picard_kernel.py \
               sinscli/integrators/kernels.py sinscli/stream/fused_kernel.py \
               sinscli/noise/allan_kernel.py sinscli/drift/jets_kernel.py \
               sinscli/motion/coning_parts.py

$(KERNELS): $(BASE) $(KERNEL_SRCS)
	$(BIN)/python -m sinscli.compiled.build || echo "sinscli: the kernels were not built" \
		"ahead of time; commands compile them on numba's JIT on first use instead"
	touch $(KERNELS)

venv: $(STAMP) $(KERNELS)

# `make test` = lint, then the fast tier: unit and contract tests, two at a time (pytest-xdist;
# a test file stays on one worker, so its module fixtures are built once).
# `make test-all` (and CI, .ci/run) = lint, then every test: also the `slow` ones, which
# start processes, send signals, start Dask clusters or take seconds (tests/conftest.py).
PYTEST := $(BIN)/python -m pytest -q -n 2 --dist loadfile
test: lint $(KERNELS)
	$(PYTEST) -m "not slow"

test-all: lint $(KERNELS)
	$(PYTEST)

lint: $(STAMP)
	$(BIN)/ruff check .

bench: $(STAMP) $(KERNELS)
	$(BIN)/python benchmarks/run.py

# `make reproduce` rebuilds every thesis artefact that is out of date, then the report.
include reproduce.mk
reproduce: $(BASE) $(KERNELS) reproduce-all

clean:
	rm -rf $(VENV) $(RUNS) sinscli/compiled/_kernels* .pytest_cache .hypothesis build *.egg-info
