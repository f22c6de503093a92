# Mapping of the real VQF recording (a hand-held MEMS IMU; data from the VQF project, MIT,
# shipped beside this file — see README.md here) into the IMU Parquet schema. The archive
# stores the sample rate (285.714 Hz) under the key sampling_rate; the gyro array is
# rad/s and the accelerometer array m/s^2 (N x 3 each; the magnetometer is not used).
# Paths are relative to this file.
#
#   sinscli import configs/real/vqf_imu_data.npz --map configs/real/vqf_mapping.yaml \
#       -o runs/vqf.parquet
description: VQF test recording (hand-held MEMS IMU, 285.714 Hz, at rest for ~8 s at the start)
source: vqf_imu_data.npz
columns:
  gyro: gyr                  # (13500, 3) float32, rad/s
  accel: acc                 # (13500, 3) float32, m/s^2
gyro_unit: rad/s
accel_unit: m/s^2
sample_rate_key: sampling_rate
