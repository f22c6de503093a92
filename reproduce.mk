# Thesis reproduction: one rule per artefact (mk/*.mk). An artefact depends on its config,
# the files that config names (REFS_<config>) and the sources of the command that writes it
# (SRC_<command>): nothing else, so touching one config or one module rebuilds only what
# reads it, then the report. Both lists come from build/make/deps.mk, generated from the
# import graph of the sources (tools/import_graph.py) and the configs (tools/config_refs.py)
# and regenerated whenever a source, a config or those tools change.
DEPS_MK    := build/make/deps.mk
DEPS_TOOLS := tools/make_deps.py tools/import_graph.py tools/config_refs.py pyproject.toml
DEPS_SCAN  := $(sort $(shell find sinscli -name '*.py' 2>/dev/null) \
                     $(shell find configs -name '*.yaml' -o -name '*.yml' 2>/dev/null))

include $(DEPS_MK)

# DEPS_INPUTS (from the fragment) lists the files it was made from: a deleted one is
# remade by an empty rule, which makes the fragment out of date instead of an error; a file
# it does not list (new, or restored with an old time stamp) forces a regeneration — once
# per make run (MAKE_RESTARTS is set after make re-reads its regenerated makefiles).
DEPS_NEW := $(filter-out $(DEPS_INPUTS),$(DEPS_SCAN))
$(DEPS_MK): $(DEPS_TOOLS) $(DEPS_SCAN) $(DEPS_INPUTS) $(if $(DEPS_NEW),$(if $(MAKE_RESTARTS),,FORCE))
	$(PYTHON) tools/make_deps.py -o $@

.PHONY: FORCE
FORCE:

THESIS_ARTEFACTS :=

include $(sort $(wildcard mk/*.mk))

REPORT_INDEX := $(RUNS)/report/index.html

$(REPORT_INDEX): $(THESIS_ARTEFACTS) $(SRC_report) | $(BASE) $(KERNELS)
	@mkdir -p $(@D)
	$(SINS) report $(RUNS) -o $(@D) --force

.PHONY: reproduce-all report deps
report: $(REPORT_INDEX)
deps: $(DEPS_MK)
reproduce-all: $(REPORT_INDEX)
	@echo "runs/thesis: $(words $(THESIS_ARTEFACTS)) artefacts and the report are up to date"
	@echo "open $(REPORT_INDEX)"
