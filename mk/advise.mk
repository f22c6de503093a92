# The design tool on the thesis's Fig. 7 question (`sinscli advise`): at 60 Hz, 1°, ε = 90°
# and 1e-3 °/h, which method and rate meet the budget at the least cost; the advice checked
# by simulation (--verify), every option in a table and the cost-against-drift figure.
ADVISE_DIR := $(RUNS)/advise
ADVISE_FIG7 := configs/advise/fig7.yaml
ADVISE_OUT := $(ADVISE_DIR)/fig7_advice.yaml $(ADVISE_DIR)/fig7_options.parquet \
	$(ADVISE_DIR)/fig7_pareto.png

$(ADVISE_OUT) &: $(ADVISE_FIG7) $(REFS_$(ADVISE_FIG7)) $(SRC_advise) | $(BASE) $(KERNELS)
	@mkdir -p $(ADVISE_DIR)
	$(SINS) advise -e $(ADVISE_FIG7) --verify -o $(ADVISE_DIR)/fig7_advice.yaml \
		--table $(ADVISE_DIR)/fig7_options.parquet --figure $(ADVISE_DIR)/fig7_pareto.png \
		--force --quiet

THESIS_ARTEFACTS += $(ADVISE_OUT)
