# A long static hold of a consumer MEMS IMU (the six_position.yaml instrument, BMI160-class:
# round numbers, not a datasheet), for `sinscli noise`: simulate it, identify the noise and
# compare with what went in (the report's noise table does).
#
#   sinscli simulate calibration -c configs/noise/static_mems.yaml --seed 1 -o static.parquet
#   sinscli noise static.parquet -o static_noise.yaml
name: static_mems
method: six_position
description: one static hold of 20 min, z axis up, for noise identification
triads: [accel, gyro]
site: {latitude_deg: 50.45, height_m: 180.0}
sample_rate_hz: 100.0
positions:
  - {name: hold, up: "+z", north: "+y", duration_s: 1200}
accel:
  bias: [0.30, -0.20, 0.45]
  noise_density_ug_rthz: 180
  quantization_sample_mg: 0.488
gyro:
  bias_deg_s: [-0.6, -0.37, 0.06]
  noise_density_deg_s_rthz: 0.007
  quantization_sample_deg_s: 0.061
