# Thesis Fig. 9: coning-drift compensation. SAKS3h4 at 200 Hz (h = 0.005 s),
# θ_m = φ_m = 1°, 20 Hz, ε = 90° (thesis: the coning drift reduced by more than an order
# of magnitude). Exact gyro increments; the record is integrated twice, without and with
# `--coning-compensation` (the method's closed-form law, 1 s sliding windows):
#
#   sinscli simulate motion -c configs/thesis/fig9.yaml -o runs/thesis/fig9/imu.parquet
#   sinscli integrate runs/thesis/fig9/imu.parquet -m SAKS3h4 --initial truth \
#       -o runs/thesis/fig9/attitude.parquet
#   sinscli integrate runs/thesis/fig9/imu.parquet -m SAKS3h4 --initial truth \
#       --coning-compensation -o runs/thesis/fig9/attitude_compensated.parquet
motion:
  kind: coning
  theta_m_deg: 1.0
  phi_m_deg: 1.0
  omega_hz: 20.0
  epsilon_deg: 90
sample_interval: 0.005
duration: 30.0
gyro_kind: increment
