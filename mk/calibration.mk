# IMU calibration artefacts (thesis chapter 2). Each depends on its config, the schedules
# and data that config names, and the sources of the one command that writes it.
CAL_DIR   := $(RUNS)/calibration
REAL_DATA := configs/real

# The accuracy study (Fig. 1 scheme, Tables 1 and 2): per-run Parquet + summary YAML, both
# written by one `sinscli calibrate --study` run (a grouped target).
# $(call cal_study_rule,NAME,CONFIG)
define cal_study_rule
$$(CAL_DIR)/$(1)_runs.parquet $$(CAL_DIR)/$(1)_summary.yaml &: $(2) $$(REFS_$(2)) \
		$$(SRC_calibrate) | $$(BASE) $$(KERNELS)
	@mkdir -p $$(CAL_DIR)
	$$(SINS) calibrate --study --config $(2) --seed 1 -o $$(CAL_DIR)/$(1)_runs.parquet \
		--summary $$(CAL_DIR)/$(1)_summary.yaml --force --quiet
THESIS_ARTEFACTS += $$(CAL_DIR)/$(1)_runs.parquet $$(CAL_DIR)/$(1)_summary.yaml
endef

$(eval $(call cal_study_rule,accel,configs/thesis/calibration_accel_aks05.yaml))
$(eval $(call cal_study_rule,gyro,configs/thesis/calibration_gyro_rl28.yaml))

# The real Ferraris session (shipped in configs/real): import through its mapping (which
# names the CSV, the section list and the schedule), then calibrate.
FERRARIS_MAP := $(REAL_DATA)/ferraris_mapping.yaml

$(CAL_DIR)/ferraris_session.parquet: $(FERRARIS_MAP) $(REFS_$(FERRARIS_MAP)) $(SRC_import) | $(BASE) $(KERNELS)
	@mkdir -p $(@D)
	$(SINS) import $(REAL_DATA)/example_ferraris_session.csv --map $< -o $@ --force --quiet

$(CAL_DIR)/ferraris_calibration.yaml: $(CAL_DIR)/ferraris_session.parquet $(SRC_calibrate) | $(BASE) $(KERNELS)
	$(SINS) calibrate $< -o $@ --force --quiet

THESIS_ARTEFACTS += $(CAL_DIR)/ferraris_session.parquet $(CAL_DIR)/ferraris_calibration.yaml
