# The reduction factor of coning-drift compensation over frequency (1–60 Hz),
# amplitude (θ_m = φ_m, 0.1–2°) and phase shift (0–180°), SAKS3h4 at 200 Hz, estimator
# over the whole record (20 periods), prediction by the closed-form law. Exact gyros:
#
#   sinscli sweep-coning -c configs/thesis/compensation_grid.yaml \
#       -o runs/thesis/compensation/grid/sweep.parquet
#
# (key compensation sets what --coning-compensation would), and the same with the estimator
# seeing RL-28-class gyro errors in compensation_grid_noise.yaml.
methods: [SAKS3h4]
amplitude_deg: [0.1, 0.5, 1.0, 2.0]
epsilon_deg: [0, 45, 90, 135, 180]
frequency: {h: 0.005, min_hz: 1.0, max_hz: 60.0, points: 60}
periods: 20
compensation: {model: law}
fit: {mu_min: 0.0, mu_max: 0.1, floor: 1.0e-13}
