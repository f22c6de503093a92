# Mapping of the real Ferraris-style session (a BMI160-class MEMS IMU moved by hand; data
# from the imucal project, MIT, shipped beside this file — see README.md here) into the
# IMU Parquet schema. Paths are relative to this file.
#
#   sinscli import configs/real/example_ferraris_session.csv \
#       --map configs/real/ferraris_mapping.yaml -o session.parquet
#   sinscli calibrate session.parquet -o calibration.yaml
description: imucal example_ferraris_session (hand-held MEMS IMU, 102.4 Hz)
source: example_ferraris_session.csv
columns:
  gyro: [gyr_x, gyr_y, gyr_z]
  accel: [acc_x, acc_y, acc_z]
gyro_unit: deg/s
accel_unit: m/s^2            # already converted upstream with nominal sensitivities, g = 9.81
sample_rate_hz: 102.4         # not stored in the CSV; see README.md here
sections_json: example_ferraris_session_list.json
schedule: ../calibration/ferraris.yaml
schedule_overrides:
  sample_rate_hz: 102.4
  site:
    # the location is not documented: the latitude is a placeholder and is not used, since
    # gravity is given and the Earth's rate is left out of the model (heading unknown; its
    # at most 15 deg/h is ~0.004 deg/s, a tenth of this gyro's per-sample noise)
    latitude_deg: 49.6
    gravity_m_s2: 9.81        # the g the upstream conversion used (data README)
    earth_rate: false
static_factor: 5              # a hold may be at most 5x noisier than the quietest hold
