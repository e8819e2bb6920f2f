%YAML:1.0
# Written by libgyrf 0.10.0 from /work/main/tests/fixtures/bags/imu_tools/sparkfun_razor.bag (2144 samples at 69.2093 Hz, 0.01 h)
# Single-valued fields take the worst axis (--choose); conventions: docs/imu-params.md of libgyrf.
# WARNING: gyro_x: the closed-loop check is poor (simulated curve 16 % from the data, median; worst 2.15x): the noise model does not describe this axis well
# WARNING: gyro_y: the closed-loop check is poor (simulated curve 30 % from the data, median; worst 2.31x): the noise model does not describe this axis well
# WARNING: gyro_z: the closed-loop check is poor (simulated curve 14 % from the data, median; worst 2.03x): the noise model does not describe this axis well
# WARNING: gyro_x: the record does not resolve the random walk K; its upper bound is written (a longer record would pin it)
# WARNING: gyro_y: the record does not resolve the random walk K; its upper bound is written (a longer record would pin it)
# WARNING: gyro_z: the record does not resolve the random walk K; its upper bound is written (a longer record would pin it)
# WARNING: accel_z: the record does not resolve the random walk K; its upper bound is written (a longer record would pin it)

imu0:
  T_i_b:
    - [1.0, 0.0, 0.0, 0.0]
    - [0.0, 1.0, 0.0, 0.0]
    - [0.0, 0.0, 1.0, 0.0]
    - [0.0, 0.0, 0.0, 1.0]
  accelerometer_noise_density: 1.648101e-01  # m/s^2/sqrt(Hz), white noise (continuous-time); accel_x; upper bound (the record does not resolve it)
  accelerometer_random_walk: 4.897269e+00  # m/s^3/sqrt(Hz), bias random walk (continuous-time); accel_y; 68 % [3.646741e+00, 6.147797e+00]
  gyroscope_noise_density: 2.787316e-01  # rad/s/sqrt(Hz), white noise (continuous-time); gyro_y; upper bound (the record does not resolve it)
  gyroscope_random_walk: 3.304895e+00  # rad/s^2/sqrt(Hz), bias random walk (continuous-time); gyro_y; upper bound (the record does not resolve it)
  rostopic: /imu/data_raw
  time_offset: 0.0
  update_rate: 69.2093
  model: "kalibr"
