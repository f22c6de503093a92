# Sensor noise from static records (`sinscli noise`): the Allan deviation and the
# noise terms of a simulated static MEMS hold (what went in is known: the report compares),
# of the real VQF record's initial rest (detected) and of the real Ferraris session's six
# holds (pooled). Each `sinscli noise` run writes X_noise.yaml and X_noise.curve.parquet
# together (a grouped target). The real records are imported by mk/calibration.mk and
# mk/ch5.mk.
NOISE_DIR := $(RUNS)/noise
NOISE_STATIC := configs/noise/static_mems.yaml

$(NOISE_DIR)/static_mems.parquet $(NOISE_DIR)/static_mems.stand.parquet &: $(NOISE_STATIC) \
		$(REFS_$(NOISE_STATIC)) $(SRC_simulate_calibration) | $(BASE) $(KERNELS)
	@mkdir -p $(NOISE_DIR)
	$(SINS) simulate calibration -c $(NOISE_STATIC) --seed 1 -o $(NOISE_DIR)/static_mems.parquet \
		--force --quiet

# $(call noise_rule,NAME,RECORD,OPTIONS,CONFIG)
define noise_rule
$$(NOISE_DIR)/$(1)_noise.yaml $$(NOISE_DIR)/$(1)_noise.curve.parquet &: $(2) $(4) \
		$$(SRC_noise) | $$(BASE) $$(KERNELS)
	@mkdir -p $$(NOISE_DIR)
	$$(SINS) noise $(2) $(3) $(if $(4),-c $(4)) -o $$(NOISE_DIR)/$(1)_noise.yaml --force --quiet
THESIS_ARTEFACTS += $$(NOISE_DIR)/$(1)_noise.yaml $$(NOISE_DIR)/$(1)_noise.curve.parquet
endef

$(eval $(call noise_rule,static_mems,$(NOISE_DIR)/static_mems.parquet,,))
$(eval $(call noise_rule,vqf,$(REAL_DIR)/vqf.parquet,--detect,))
$(eval $(call noise_rule,ferraris,$(CAL_DIR)/ferraris_session.parquet,,configs/noise/ferraris_holds.yaml))

THESIS_ARTEFACTS += $(NOISE_DIR)/static_mems.parquet $(NOISE_DIR)/static_mems.stand.parquet
