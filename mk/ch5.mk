# Chapter-5 artefacts (thesis ch. 5: stand sessions of the Arsenal IMU, initial alignment).
# Each depends on its config (and the files that names) and on the sources of the one
# command that writes it (see reproduce.mk).
CH5_DIR := $(RUNS)/ch5

# Simulated stand sessions with exact truth: fixed base, 1 s rotations about each axis at
# 89.967 °/s, 1°/2 Hz coning (seed 1), each aligned on its first 60 s (at rest).
# $(call ch5_session_rule,NAME)
define ch5_session_rule
$$(CH5_DIR)/$(1).parquet: configs/thesis/ch5_$(1).yaml $$(REFS_configs/thesis/ch5_$(1).yaml) \
		$$(SRC_simulate_stand) | $$(STAMP)
	@mkdir -p $$(@D)
	$$(SINS) simulate stand -c $$< --seed 1 -o $$@ --force --quiet

$$(CH5_DIR)/$(1).alignment.yaml: $$(CH5_DIR)/$(1).parquet $$(SRC_align) | $$(STAMP)
	$$(SINS) align $$< --window 0:60 -o $$@ --force --quiet
THESIS_ARTEFACTS += $$(CH5_DIR)/$(1).parquet $$(CH5_DIR)/$(1).alignment.yaml
endef

$(foreach case,fixed_base rotation_x rotation_y rotation_z coning,\
	$(eval $(call ch5_session_rule,$(case))))

# Alignment errors against their theoretical limits over many seeds (report table
# ch5_alignment_accuracy).
$(CH5_DIR)/alignment_study.yaml: configs/alignment/study.yaml \
		$(REFS_configs/alignment/study.yaml) $(SRC_align) | $(STAMP)
	@mkdir -p $(@D)
	$(SINS) align --study -c $< --seed 1 -o $@ --force --quiet

THESIS_ARTEFACTS += $(CH5_DIR)/alignment_study.yaml
