# Chapter-5 artefacts (thesis ch. 5: stand sessions of the Arsenal IMU, initial alignment).
# Each depends on its config (and the files that names) and on the sources of the one
# command that writes it (see reproduce.mk).
CH5_DIR := $(RUNS)/ch5

# Simulated stand sessions with exact truth: fixed base, 1 s rotations about each axis at
# 89.967 °/s, 1°/2 Hz coning (seed 1), each aligned on its first 60 s (at rest).
# $(call ch5_session_rule,NAME)
define ch5_session_rule
$$(CH5_DIR)/$(1).parquet: configs/thesis/ch5_$(1).yaml $$(REFS_configs/thesis/ch5_$(1).yaml) \
		$$(SRC_simulate_stand) | $$(BASE) $$(KERNELS)
	@mkdir -p $$(@D)
	$$(SINS) simulate stand -c $$< --seed 1 -o $$@ --force --quiet

$$(CH5_DIR)/$(1).alignment.yaml: $$(CH5_DIR)/$(1).parquet $$(SRC_align) | $$(BASE) $$(KERNELS)
	$$(SINS) align $$< --window 0:60 -o $$@ --force --quiet
THESIS_ARTEFACTS += $$(CH5_DIR)/$(1).parquet $$(CH5_DIR)/$(1).alignment.yaml
endef

$(foreach case,fixed_base rotation_x rotation_y rotation_z coning,\
	$(eval $(call ch5_session_rule,$(case))))

# Alignment errors against their theoretical limits over many seeds (report table
# ch5_alignment_accuracy).
# It uses no compiled kernel (tests/test_compiled_kernels.py checks), so with `make -j2` it
# runs while they are built: the longest artefact (~45 s) off the critical path.
$(CH5_DIR)/alignment_study.yaml: configs/alignment/study.yaml \
		$(REFS_configs/alignment/study.yaml) $(SRC_align) | $(BASE)
	@mkdir -p $(@D)
	$(SINS) align --study -c $< --seed 1 -o $@ --force --quiet

THESIS_ARTEFACTS += $(CH5_DIR)/alignment_study.yaml

# The attitude pipeline on each session (thesis ch. 5): from its alignment, relative to the
# geographic frame (Earth rate removed), by SAKS3h4; the fixed base also relative to inertial
# space (no Earth-rate term: the attitude turns with the Earth). Report items ch5_*.
# $(call ch5_attitude_rule,NAME,OUTPUT SUFFIX,OPTIONS)
define ch5_attitude_rule
$$(CH5_DIR)/$(1).$(2).parquet: $$(CH5_DIR)/$(1).parquet $$(CH5_DIR)/$(1).alignment.yaml \
		$$(SRC_integrate) | $$(BASE) $$(KERNELS)
	$$(SINS) integrate $$< -m SAKS3h4 --alignment $$(CH5_DIR)/$(1).alignment.yaml $(3) \
		-o $$@ --force --quiet
THESIS_ARTEFACTS += $$(CH5_DIR)/$(1).$(2).parquet
endef

$(foreach case,fixed_base rotation_x rotation_y rotation_z coning,\
	$(eval $(call ch5_attitude_rule,$(case),attitude,--earth-rate)))
$(eval $(call ch5_attitude_rule,fixed_base,attitude_inertial,--no-earth-rate))

# The real recordings (configs/real). The Ferraris session (imported and calibrated in
# mk/calibration.mk): each hand turn integrated on its own section, with the session's own
# calibration and without it (rate samples to increments by the cubic rule for SAKS3h4).
REAL_DIR := $(CH5_DIR)/real
FERRARIS_SESSION := $(RUNS)/calibration/ferraris_session.parquet
FERRARIS_CAL := $(RUNS)/calibration/ferraris_calibration.yaml

# $(call ferraris_turn_rule,SECTION)
define ferraris_turn_rule
$$(REAL_DIR)/ferraris_$(1).calibrated.parquet: $$(FERRARIS_SESSION) $$(FERRARIS_CAL) \
		$$(SRC_integrate) | $$(BASE) $$(KERNELS)
	@mkdir -p $$(@D)
	$$(SINS) integrate $$< -m SAKS3h4 --section $(1) --rate-to-increment cubic \
		--calibration $$(FERRARIS_CAL) -o $$@ --force --quiet

$$(REAL_DIR)/ferraris_$(1).uncalibrated.parquet: $$(FERRARIS_SESSION) $$(SRC_integrate) | $$(BASE) $$(KERNELS)
	@mkdir -p $$(@D)
	$$(SINS) integrate $$< -m SAKS3h4 --section $(1) --rate-to-increment cubic -o $$@ \
		--force --quiet
THESIS_ARTEFACTS += $$(REAL_DIR)/ferraris_$(1).calibrated.parquet \
	$$(REAL_DIR)/ferraris_$(1).uncalibrated.parquet
endef

$(foreach section,x_rot y_rot z_rot,$(eval $(call ferraris_turn_rule,$(section))))

# The hand-held VQF recording: imported, aligned by leveling on the rest it starts with
# (heading unknown: a MEMS gyro cannot see the Earth's rate; the latitude, not recorded, is
# a mid-latitude placeholder that only sets gravity), and integrated relative to inertial
# space with the alignment's gyro bias removed and without.
VQF_MAP := configs/real/vqf_mapping.yaml

$(REAL_DIR)/vqf.parquet: $(VQF_MAP) $(REFS_$(VQF_MAP)) $(SRC_import) | $(BASE) $(KERNELS)
	@mkdir -p $(@D)
	$(SINS) import configs/real/vqf_imu_data.npz --map $< -o $@ --force --quiet

$(REAL_DIR)/vqf.alignment.yaml: $(REAL_DIR)/vqf.parquet $(SRC_align) | $(BASE) $(KERNELS)
	$(SINS) align $< --latitude-deg 49 --heading unknown -o $@ --force --quiet

$(REAL_DIR)/vqf.attitude.parquet: $(REAL_DIR)/vqf.parquet $(REAL_DIR)/vqf.alignment.yaml \
		$(SRC_integrate) | $(BASE) $(KERNELS)
	$(SINS) integrate $< -m SAKS3h4 --alignment $(REAL_DIR)/vqf.alignment.yaml \
		--alignment-bias --rate-to-increment cubic -o $@ --force --quiet

$(REAL_DIR)/vqf.attitude_no_bias.parquet: $(REAL_DIR)/vqf.parquet $(REAL_DIR)/vqf.alignment.yaml \
		$(SRC_integrate) | $(BASE) $(KERNELS)
	$(SINS) integrate $< -m SAKS3h4 --alignment $(REAL_DIR)/vqf.alignment.yaml \
		--rate-to-increment cubic -o $@ --force --quiet

THESIS_ARTEFACTS += $(REAL_DIR)/vqf.parquet $(REAL_DIR)/vqf.alignment.yaml \
	$(REAL_DIR)/vqf.attitude.parquet $(REAL_DIR)/vqf.attitude_no_bias.parquet
