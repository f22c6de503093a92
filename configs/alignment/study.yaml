# Alignment errors against their theoretical limits over many seeds (thesis stage 2;
# issue "the attitude system on your own recordings"): fixed-base stand sessions at Kyiv
# with three sensor classes, leveling + gyrocompassing on windows of 30, 100 and 300 s,
# predicted vs observed RMS of roll, pitch and heading error.
#
#   sinscli align --study -c configs/alignment/study.yaml --seed 1 \
#       -o runs/thesis/ch5/alignment_study.yaml
#
# Sensor errors are residual errors after calibration (per-session instabilities, noise,
# quantization); `sources` says where each number comes from.
name: alignment_study
runs: 200
site: {latitude_deg: 50.45, height_m: 180.0}
sample_rate_hz: 100.0
windows_s: [30.0, 100.0, 300.0]
tilt_sigma_deg: 2.0
classes:
  - name: navigation
    description: RL-28-class ring-laser gyros, AKS-05-class accelerometers (thesis ch. 5 IMU)
    gyro_kind: increment
    accel_kind: increment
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
  - name: tactical
    description: tactical-grade fibre-optic gyros and MEMS accelerometers
    gyro_kind: rate
    accel_kind: specific_force
    gyro:
      bias_instability_deg_h: 0.2
      scale_factor_instability_ppm: 50
      noise_density_deg_rth: 0.05
    accel:
      bias_instability_ug: 200
      scale_factor_instability_ppm: 300
      noise_density_ug_rthz: 50
  - name: mems
    description: consumer MEMS IMU (BMI160 class), after a Ferraris-style calibration
    gyro_kind: rate
    accel_kind: specific_force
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
sources:
  navigation: "as the chapter-5 fixed-base config: thesis Tables 1-2 instabilities, assumed noise and pulse weights of the calibration configs"
  tactical: "assumption: 0.2 deg/h bias repeatability and 0.05 deg/sqrt(h) ARW (tactical FOG), 200 ug / 50 ug/sqrt(Hz) accelerometers"
  mems: "assumption: BMI160-class datasheet figures: gyro 0.007 deg/s/sqrt(Hz), 16-bit at +-2000 deg/s (0.061 deg/s LSB); residual bias after calibration 0.1 deg/s; accelerometer 180 ug/sqrt(Hz), 16-bit at +-16 g (0.488 mg LSB), 2 mg residual bias"
  sample_rate: "assumption: 100 Hz (the errors of a window mean do not depend on it, beyond the quantization of sampled outputs)"
  attitude: "each run: yaw uniform, pitch and roll normal with 2 deg"
