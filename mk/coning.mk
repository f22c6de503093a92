# Coning-drift artefacts (thesis chapter 4). Each depends on its config (and the files that
# names) and on the sources of the one command that writes it (see reproduce.mk).
$(RUNS)/fig4/imu.parquet: configs/thesis/fig4.yaml $(REFS_configs/thesis/fig4.yaml) \
		$(SRC_simulate_motion) | $(BASE) $(KERNELS)
	@mkdir -p $(@D)
	$(SINS) simulate motion -c $< -o $@ --force

$(RUNS)/fig4/attitude.parquet: $(RUNS)/fig4/imu.parquet $(SRC_integrate) | $(BASE) $(KERNELS)
	$(SINS) integrate $< -m poisson-rk4 --initial truth -o $@ --force

$(RUNS)/fig4/imu_hold.parquet: configs/thesis/fig4_hold.yaml $(REFS_configs/thesis/fig4_hold.yaml) \
		$(SRC_simulate_motion) | $(BASE) $(KERNELS)
	@mkdir -p $(@D)
	$(SINS) simulate motion -c $< -o $@ --force

$(RUNS)/fig4/attitude_hold.parquet: $(RUNS)/fig4/imu_hold.parquet $(SRC_integrate) | $(BASE) $(KERNELS)
	$(SINS) integrate $< -m poisson-rk4-hold --initial truth -o $@ --force

# One `sinscli sweep-coning` run writes X/sweep.parquet and X/sweep.fits.yaml: a grouped
# target (&:), so the recipe runs once for both and a missing fits file reruns it.
# $(call sweep_rule,FOLDER,CONFIG)
define sweep_rule
$$(RUNS)/$(1)/sweep.parquet $$(RUNS)/$(1)/sweep.fits.yaml &: $(2) $$(REFS_$(2)) \
		$$(SRC_sweep_coning) | $$(BASE) $$(KERNELS)
	@mkdir -p $$(@D)
	$$(SINS) sweep-coning -c $(2) -o $$(RUNS)/$(1)/sweep.parquet --force --quiet
THESIS_ARTEFACTS += $$(RUNS)/$(1)/sweep.parquet $$(RUNS)/$(1)/sweep.fits.yaml
endef

$(eval $(call sweep_rule,fig5,configs/thesis/fig5.yaml))
$(eval $(call sweep_rule,phase,configs/thesis/phase.yaml))
$(eval $(call sweep_rule,fig7,configs/thesis/fig7.yaml))
$(eval $(call sweep_rule,all,configs/thesis/all_methods.yaml))
$(eval $(call sweep_rule,amplitude,configs/thesis/amplitude.yaml))
# every method at nine amplitudes and three phases: where the two-term law holds to 1 %
$(eval $(call sweep_rule,law_amplitude,configs/thesis/law_amplitude.yaml))

THESIS_ARTEFACTS += $(RUNS)/fig4/attitude.parquet $(RUNS)/fig4/attitude_hold.parquet
