# IMU calibration artefacts (thesis chapter 2). Each is keyed on its configs and the sources.
CAL_DIR       := $(RUNS)/calibration
CAL_SCHEDULES := $(wildcard configs/calibration/*.yaml)
REAL_DATA     := configs/real

# The accuracy study (Fig. 1 scheme, Tables 1 and 2): per-run Parquet + summary YAML, both
# written by one command (a two-target pattern rule: one recipe run makes both files).
CAL_STUDY_accel := configs/thesis/calibration_accel_aks05.yaml
CAL_STUDY_gyro  := configs/thesis/calibration_gyro_rl28.yaml

$(CAL_DIR)/%_runs.parquet $(CAL_DIR)/%_summary.yaml: $(CAL_STUDY_accel) $(CAL_STUDY_gyro) $(CAL_SCHEDULES) $(SRC) | $(STAMP)
	@mkdir -p $(CAL_DIR)
	$(SINS) calibrate --study --config $(CAL_STUDY_$*) --seed 1 -o $(CAL_DIR)/$*_runs.parquet \
		--summary $(CAL_DIR)/$*_summary.yaml --force --quiet

# The real Ferraris session: import through the shipped mapping, then calibrate.
$(CAL_DIR)/ferraris_session.parquet: configs/real/ferraris_mapping.yaml configs/calibration/ferraris.yaml \
		$(REAL_DATA)/example_ferraris_session.csv $(REAL_DATA)/example_ferraris_session_list.json $(SRC) | $(STAMP)
	@mkdir -p $(@D)
	$(SINS) import $(REAL_DATA)/example_ferraris_session.csv --map $< -o $@ --force --quiet

$(CAL_DIR)/ferraris_calibration.yaml: $(CAL_DIR)/ferraris_session.parquet $(SRC)
	$(SINS) calibrate $< -o $@ --force --quiet

THESIS_ARTEFACTS += $(CAL_DIR)/accel_runs.parquet $(CAL_DIR)/accel_summary.yaml \
	$(CAL_DIR)/gyro_runs.parquet $(CAL_DIR)/gyro_summary.yaml \
	$(CAL_DIR)/ferraris_calibration.yaml
