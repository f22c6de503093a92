# A Ferraris-style session (Ferraris, Grimaldi & Parvis 1995): six static holds (k_p: +k
# axis up, k_a: +k axis down) and one rotation by a known angle about each axis — a full
# turn clockwise seen from above about the vertical k axis in the k_p pose, i.e. -360 deg
# about +k. Accelerometers: six-position closed form on the holds; gyros: bias from the holds,
# matrix from the integrated rotations. The section names match the real recording in
# configs/real (see configs/real/ferraris_mapping.yaml).
#
#   sinscli simulate calibration --config configs/calibration/ferraris.yaml --seed 1 -o s.parquet
name: ferraris
method: ferraris
description: six static holds plus a known full turn about each axis
triads: [accel, gyro]
site: {latitude_deg: 50.45, height_m: 180.0}
sample_rate_hz: 100.0
transition_s: 5.0
setup_s: 0.0
positions:
  - {name: x_p, up: "+x", north: "+y", duration_s: 6}
  - {name: x_a, up: "-x", north: "+y", duration_s: 6}
  - {name: y_p, up: "+y", north: "+z", duration_s: 6}
  - {name: y_a, up: "-y", north: "+z", duration_s: 6}
  - {name: z_p, up: "+z", north: "+y", duration_s: 6}
  - {name: z_a, up: "-z", north: "+y", duration_s: 6}
  - {name: x_rot, up: "+x", north: "+y", turn_deg: [-360, 0, 0], duration_s: 3}
  - {name: y_rot, up: "+y", north: "+z", turn_deg: [0, -360, 0], duration_s: 3}
  - {name: z_rot, up: "+z", north: "+y", turn_deg: [0, 0, -360], duration_s: 3}
# example instrument for `simulate calibration` (a consumer MEMS IMU, BMI160-class; round
# numbers, not a datasheet)
accel:
  bias: [0.30, -0.20, 0.45]
  scale_factor: [0.010, -0.006, 0.004]
  cross_coupling: [[0, 0.004, -0.003], [0.002, 0, 0.005], [-0.004, 0.003, 0]]
  noise_density_ug_rthz: 180
  quantization_sample_mg: 0.488
gyro:
  bias_deg_s: [-0.6, -0.37, 0.06]
  scale_factor: [0.02, -0.01, 0.015]
  cross_coupling: [[0, 0.003, -0.002], [0.004, 0, 0.002], [-0.001, 0.003, 0]]
  noise_density_deg_s_rthz: 0.007
  quantization_sample_deg_s: 0.061
stand:
  positioning_error_deg: 0.5
