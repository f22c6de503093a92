# Mapping of a sensor_msgs/Imu topic exported by ROS 1's `rostopic echo -p` (the
# "plotting-friendly" CSV) into the IMU Parquet schema:
#
#   rostopic echo -b x.bag -p /imu > imu.csv
#   sinscli import imu.csv --map configs/ros/rostopic_echo_imu_mapping.yaml -o imu.parquet
#
# Its layout (ros_comm tools/rostopic/src/rostopic/__init__.py, _str_plot_fields and
# _str_plot): one header line "%time,field.header.seq,field.header.stamp,
# field.header.frame_id,field.orientation.x,...,field.orientation.w,
# field.orientation_covariance0,...,field.orientation_covariance8,
# field.angular_velocity.x,...,field.angular_velocity_covariance0,...,
# field.linear_acceleration.x,...,field.linear_acceleration_covariance8", then one line per
# message. %time is the bag's receive time with -b (the header stamp without it), and
# field.header.stamp the header stamp, both integer nanoseconds; the numbers are Python's
# str() of the floats (Noetic, Python 3: the shortest text that reads back to the same
# float). Units by REP 145: rad/s and m/s^2. Importing the bag itself gives the same
# table (`sinscli import x.bag -o imu.parquet`; tests/test_import_rosbag.py).
description: sensor_msgs/Imu topic written by `rostopic echo -b BAG -p TOPIC`
columns:
  time: field.header.stamp
  gyro: [field.angular_velocity.x, field.angular_velocity.y, field.angular_velocity.z]
  accel: [field.linear_acceleration.x, field.linear_acceleration.y,
          field.linear_acceleration.z]
time_unit: ns
gyro_unit: rad/s
accel_unit: m/s^2
csv:
  delimiter: ","
  header_rows: 1
  # the header starts with '%' (%time): not a comment here
  comment: "#"
