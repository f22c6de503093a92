# Thesis chapter 5, fixed base: the Arsenal IMU (RL-28A ring-laser gyros, AKS-05M quartz
# pendulous accelerometers) at rest on a stand in Kyiv, outputs already calibrated. The
# first 60 s are the alignment window (`sinscli align`), the 100 s after it the thesis's
# fixed-base run (drift as the Earth-rate projections predict, 13.3" over 100 s).
#
#   sinscli simulate stand -c configs/thesis/ch5_fixed_base.yaml --seed 1 \
#       -o runs/thesis/ch5/fixed_base.parquet
#   sinscli align runs/thesis/ch5/fixed_base.parquet --window 0:60 -o runs/thesis/ch5/fixed_base.alignment.yaml
#
# The sensor errors are the *residual* errors after calibration: the per-session
# instabilities, noise and quantization of configs/thesis/calibration_gyro_rl28.yaml and
# calibration_accel_aks05.yaml (their fixed bias, scale factor and cross-coupling are what
# the calibration removes, so they are zero here). `sources` says where each number is from.
name: ch5_fixed_base
site: {latitude_deg: 50.45, height_m: 180.0}
sample_rate_hz: 400.0
gyro_kind: increment
accel_kind: increment
initial_euler_deg: [30.0, 0.5, -0.3]
segments:
  - {kind: static, duration_s: 160.0}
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
  site: "assumption: Kyiv, 50.45 N, 180 m (the thesis's university), as in the calibration configs"
  sample_rate: "assumption: 400 Hz (the thesis does not say; 200 Hz to 2 kHz is the range of the Arsenal IMU's output)"
  attitude: "assumption: yaw 30 deg, pitch 0.5 deg, roll -0.3 deg (the stand's attitude is not given)"
  duration: "60 s alignment window (assumption) + 100 s (thesis ch. 5 fixed-base run)"
  gyro: "residual RL-28-class errors after calibration: bias instability 0.005 deg/h and scale-factor instability 3 ppm (thesis Table 2), ARW 0.003 deg/sqrt(h) and 2 arcsec pulses (assumptions of the RL-28 calibration study config)"
  accel: "residual AKS-05-class errors after calibration: bias instability 50 ug and scale-factor instability 146 ppm (thesis Table 1), 1.37 ug/sqrt(Hz) and 0.1 mm/s pulses (assumptions of the AKS-05 calibration study config)"
