# As compensation_grid.yaml, but the coning estimator sees RL-28-class gyro errors
# (configs/thesis/calibration_gyro_rl28.yaml: angle random walk 0.003 deg/sqrt(h), 2 arcsec
# output pulses); the attitude is integrated from the exact gyros, so the drift left is the
# algorithmic drift minus a prediction made from noisy estimates:
#
#   sinscli sweep-coning -c configs/thesis/compensation_grid_noise.yaml \
#       -o runs/thesis/compensation/grid_noise/sweep.parquet
methods: [SAKS3h4]
amplitude_deg: [0.1, 0.5, 1.0, 2.0]
epsilon_deg: [0, 45, 90, 135, 180]
frequency: {h: 0.005, min_hz: 1.0, max_hz: 60.0, points: 60}
periods: 20
compensation: {model: law, arw_deg_rth: 0.003, quantization_arcsec: 2, seed: 1}
fit: {mu_min: 0.0, mu_max: 0.1, floor: 1.0e-13}
