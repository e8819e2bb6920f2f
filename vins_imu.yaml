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
# Discrete (per-sample) values at 69.2093 Hz, as the VINS preintegration uses them: *_n = density x sqrt(rate), *_w = random walk x sqrt(rate).
acc_n: 1.371090e+00  # m/s^2; accel_x; upper bound (not resolved)
acc_w: 4.074142e+01  # m/s^3; accel_y; 68 % [3.033801e+01, 5.114483e+01]
gyr_n: 2.318827e+00  # rad/s; gyro_y; upper bound (not resolved)
gyr_w: 2.749413e+01  # rad/s^2; gyro_y; upper bound (not resolved)
g_norm: 9.80665  # standard gravity; set your local value
