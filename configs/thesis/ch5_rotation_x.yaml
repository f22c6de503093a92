# Thesis chapter 5, constant rotation about the IMU's x axis: 60 s at rest (the alignment
# window), then the stand turns at a measured 89.967 deg/s for 1 s (thesis: about z the
# stand turned 89.967 deg and the system showed 89.966 deg), then 10 s at rest.
#
#   sinscli simulate stand -c configs/thesis/ch5_rotation_x.yaml --seed 1 \
#       -o runs/thesis/ch5/rotation_x.parquet
#
# Sensor errors: the residual errors after calibration, as in ch5_fixed_base.yaml.
name: ch5_rotation_x
site: {latitude_deg: 50.45, height_m: 180.0}
sample_rate_hz: 1000.0
gyro_kind: increment
accel_kind: increment
initial_euler_deg: [30.0, 0.5, -0.3]
segments:
  - {kind: static, duration_s: 60.0}
  - {kind: rotation, duration_s: 1.0, rate_deg_s: [89.967, 0, 0]}
  - {kind: static, duration_s: 10.0}
gyro:
  bias_instability_deg_h: 0.005
  scale_factor_instability_ppm: 3
  noise_density_deg_rth: 0.003
  quantization_increment_arcsec: 2
accel:
  bias_instability_ug: 50
  scale_factor_instability_ppm: 146
  noise_density_ug_rthz: 1.37
  quantization_increment: 1.0e-4
sources:
  rotation: "thesis ch. 5: 89.967 deg/s for 1 s (the thesis reports the z axis; x and y are ours)"
  sample_rate: "assumption: 1 kHz (0.09 deg per sample at 89.967 deg/s)"
  static: "assumption: 60 s alignment window before, 10 s after"
  sensors: "as in the chapter-5 fixed-base config (residual RL-28/AKS-05 errors after calibration)"
