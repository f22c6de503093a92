# Thesis chapter 5, coning on the stand: 1 deg amplitudes at 2 Hz with a 90 deg phase shift
# (thesis: yaw and roll oscillation amplitudes 1.0480 deg and 1.0382 deg, no visible
# algorithmic drift), after 60 s at rest (the alignment window). The coning starts where
# the rest ends (ThesisConing about the rest attitude, sinscli/motion/stand.py).
#
#   sinscli simulate stand -c configs/thesis/ch5_coning.yaml --seed 1 \
#       -o runs/thesis/ch5/coning.parquet
#
# Sensor errors: the residual errors after calibration, as in ch5_fixed_base.yaml.
name: ch5_coning
site: {latitude_deg: 50.45, height_m: 180.0}
sample_rate_hz: 1000.0
gyro_kind: increment
accel_kind: increment
initial_euler_deg: [30.0, 0.5, -0.3]
segments:
  - {kind: static, duration_s: 60.0}
  - {kind: coning, duration_s: 20.0, theta_m_deg: 1.0, phi_m_deg: 1.0, omega_hz: 2.0,
     epsilon_deg: 90.0}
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
  coning: "thesis ch. 5: 1 deg, 2 Hz, phase shift 90 deg"
  sample_rate: "assumption: 1 kHz (the thesis does not give h)"
  duration: "assumption: 60 s at rest, then 20 s (40 periods) of coning"
  sensors: "as in the chapter-5 fixed-base config (residual RL-28/AKS-05 errors after calibration)"
