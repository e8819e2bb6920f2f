% Written by libgyrf 0.10.0 from /work/main/tests/fixtures/bags/imu_tools/sparkfun_razor.bag (2144 samples at 69.2093 Hz, 0.01 h)
% Single-valued fields take the worst axis (--choose); conventions: docs/imu-params.md of libgyrf.
% WARNING: gyro_x: the closed-loop check is poor (simulated curve 16 % from the data, median; worst 2.15x): the noise model does not describe this axis well
% WARNING: gyro_y: the closed-loop check is poor (simulated curve 30 % from the data, median; worst 2.31x): the noise model does not describe this axis well
% WARNING: gyro_z: the closed-loop check is poor (simulated curve 14 % from the data, median; worst 2.03x): the noise model does not describe this axis well
% WARNING: gyro_x: the record does not resolve the random walk K; its upper bound is written (a longer record would pin it)
% WARNING: gyro_y: the record does not resolve the random walk K; its upper bound is written (a longer record would pin it)
% WARNING: gyro_z: the record does not resolve the random walk K; its upper bound is written (a longer record would pin it)
% WARNING: accel_z: the record does not resolve the random walk K; its upper bound is written (a longer record would pin it)
gyro = gyroparams('NoiseDensity', [9.784845e-02 2.787316e-01 6.509686e-02], ...  % rad/s/sqrt(Hz)
    'BiasInstability', [6.218250e-01 1.202503e+00 4.949620e-01], ...  % rad/s (Allan floor / 0.664)
    'RandomWalk', [1.189481e+00 3.304895e+00 1.031102e+00]);  % rad/s*sqrt(Hz)
accel = accelparams('NoiseDensity', [1.648101e-01 9.177536e-02 1.412771e-01], ...  % m/s^2/sqrt(Hz)
    'BiasInstability', [2.526333e+00 1.213885e+00 3.097681e+00], ...  % m/s^2
    'RandomWalk', [4.099169e+00 4.897269e+00 2.455241e+00]);  % m/s^2*sqrt(Hz)
imu = imuSensor('accel-gyro', 'SampleRate', 69.2093, 'Gyroscope', gyro, 'Accelerometer', accel);
