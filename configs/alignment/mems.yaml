# `sinscli align` for a consumer MEMS IMU (BMI160 class) at rest, e.g. on a table before a
# hand-held recording: the default detector, and the sensors' error levels after a
# Ferraris-style calibration for the expected accuracy of leveling. Gyrocompassing is
# refused by its conditioning checks (the gyro's noise and bias are far above the Earth's
# rate), so the heading comes out unknown unless --heading-deg gives one.
#
#   sinscli align RECORD.parquet -c configs/alignment/mems.yaml --latitude-deg 49 -o a.yaml
heading: auto
detector:
  min_duration_s: 2.0
gyro:
  bias_instability_deg_h: 360
  scale_factor_instability_ppm: 2000
  noise_density_deg_s_rthz: 0.007
  quantization_sample_deg_s: 0.061
accel:
  bias_instability_mg: 2
  scale_factor_instability_ppm: 1000
  noise_density_ug_rthz: 180
  quantization_sample_mg: 0.488
