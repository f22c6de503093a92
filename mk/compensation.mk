# Coning-drift compensation artefacts (thesis §4 "Compensation method", Fig. 9).
# Each depends on its config (and the files that names) and on the sources of the one
# command that writes it (see reproduce.mk).
$(RUNS)/fig9/imu.parquet: configs/thesis/fig9.yaml $(REFS_configs/thesis/fig9.yaml) \
		$(SRC_simulate_motion) | $(BASE) $(KERNELS)
	@mkdir -p $(@D)
	$(SINS) simulate motion -c $< -o $@ --force

$(RUNS)/fig9/attitude.parquet: $(RUNS)/fig9/imu.parquet $(SRC_integrate) | $(BASE) $(KERNELS)
	$(SINS) integrate $< -m SAKS3h4 --initial truth -o $@ --force --quiet

$(RUNS)/fig9/attitude_compensated.parquet: $(RUNS)/fig9/imu.parquet $(SRC_integrate) | $(BASE) $(KERNELS)
	$(SINS) integrate $< -m SAKS3h4 --initial truth --coning-compensation -o $@ --force --quiet

# the same with model (13) of the Fig. 7 sweep, the thesis's predictor (coning.mk's rule)
$(RUNS)/fig9/attitude_compensated_model13.parquet: $(RUNS)/fig9/imu.parquet \
		$(RUNS)/fig7/sweep.fits.yaml $(SRC_integrate) | $(BASE) $(KERNELS)
	$(SINS) integrate $< -m SAKS3h4 --initial truth \
		--coning-compensation $(RUNS)/fig7/sweep.fits.yaml -o $@ --force --quiet

# the reduction-factor grids: sweep-coning with key 'compensation' (exact / noisy estimator);
# written out here, not with coning.mk's sweep_rule (this file is included before it)
$(RUNS)/compensation/grid/sweep.parquet $(RUNS)/compensation/grid/sweep.fits.yaml &: \
		configs/thesis/compensation_grid.yaml $(REFS_configs/thesis/compensation_grid.yaml) \
		$(SRC_sweep_coning) | $(BASE) $(KERNELS)
	@mkdir -p $(@D)
	$(SINS) sweep-coning -c $< -o $(RUNS)/compensation/grid/sweep.parquet --force --quiet

$(RUNS)/compensation/grid_noise/sweep.parquet $(RUNS)/compensation/grid_noise/sweep.fits.yaml &: \
		configs/thesis/compensation_grid_noise.yaml \
		$(REFS_configs/thesis/compensation_grid_noise.yaml) $(SRC_sweep_coning) | $(BASE) $(KERNELS)
	@mkdir -p $(@D)
	$(SINS) sweep-coning -c $< -o $(RUNS)/compensation/grid_noise/sweep.parquet --force --quiet

# the phase-shift estimation study (a library function, not a command: its own modules)
$(RUNS)/compensation/phase_study.csv: sinscli/drift/phase_study.py \
		sinscli/drift/coning_estimate.py sinscli/drift/compensation.py | $(BASE) $(KERNELS)
	@mkdir -p $(@D)
	$(BIN)/python -m sinscli.drift.phase_study -o $@ > /dev/null

THESIS_ARTEFACTS += $(RUNS)/fig9/attitude.parquet $(RUNS)/fig9/attitude_compensated.parquet \
	$(RUNS)/fig9/attitude_compensated_model13.parquet \
	$(RUNS)/compensation/grid/sweep.parquet $(RUNS)/compensation/grid_noise/sweep.parquet \
	$(RUNS)/compensation/phase_study.csv
