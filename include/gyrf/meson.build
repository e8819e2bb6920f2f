version_h = configure_file(
  input: 'gyrf-version.h.in',
  output: 'gyrf-version.h',
  configuration: conf)

public_headers = files('gyrf.h', 'gyrf-common.h', 'gyrf-ar.h', 'gyrf-allan.h', 'gyrf-estimator.h', 'gyrf-source.h', 'gyrf-time.h', 'gyrf-imu.h', 'gyrf-lot.h', 'gyrf-recording.h', 'gyrf-monitor.h')
install_headers(public_headers, version_h, subdir: 'gyrf')
