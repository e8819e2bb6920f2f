test('cli-identify', find_program('bash'),
  args: [files('test-identify.sh'), gyrf_exe, meson.project_source_root() / 'tests' / 'fixtures',
         python3.full_path()],
  protocol: 'tap', suite: 'cli', timeout: 300)
test('cli-allan', find_program('bash'),
  args: [files('test-allan.sh'), gyrf_exe, meson.project_source_root() / 'tests' / 'reference',
         python3.full_path()],
  protocol: 'tap', suite: 'cli', timeout: 300)
test('cli-estimators', find_program('bash'),
  args: [files('test-estimators.sh'), gyrf_exe, meson.project_source_root() / 'tests' / 'fixtures',
         python3.full_path()],
  protocol: 'tap', suite: 'cli', timeout: 300)
test('cli-noise-terms', python3,
  args: [files('test-noise-terms.py'), gyrf_exe],
  protocol: 'tap', suite: 'cli', timeout: 600)
test('cli-product', find_program('bash'),
  args: [files('test-product.sh'), gyrf_exe, meson.project_source_root(),
         python3.full_path(),
         meson.project_source_root() / 'docs' / 'gyrf.1.scd',
         (is_variable('plplot_dep') and plplot_dep.found()) ? 'plots' : 'no-plots'],
  priority: 7, # about 2 min under AddressSanitizer at -O1: started early
  protocol: 'tap', suite: 'cli', timeout: 1500)
test('cli-live', find_program('bash'),
  args: [files('test-live.sh'), gyrf_exe, python3.full_path()],
  protocol: 'tap', suite: 'cli', timeout: 300)
test('cli-noise-real', python3,
  args: [files('test-noise-real.py'), gyrf_exe, meson.project_source_root()],
  protocol: 'tap', suite: 'cli', timeout: 300)
# The ADIS16405 recordings are non-free: read from $GYRF_EXTRA_DATA, exit 77 (SKIP) without it.
test('cli-noise-real-adis16405', python3,
  args: [files('test-noise-real.py'), gyrf_exe, meson.project_source_root(), 'adis'],
  suite: 'cli', timeout: 600)
# Real recordings, a 2^21-sample synthetic gyro under five statistics, a 1e6-sample
# plot: about a minute here, several under AddressSanitizer.
test('cli-user-path', python3,
  args: [files('test-user-path.py'), gyrf_exe, meson.project_source_root()],
  priority: 8, # the longest under the sanitizers (about 3 min): started early
  protocol: 'tap', suite: 'cli', timeout: 1500)
test('cli-faults', python3,
  args: [files('test-faults.py'), gyrf_exe],
  protocol: 'tap', suite: 'cli', timeout: 600)
if any_bag
  test('cli-rosbag2-suite', python3,
    args: [files('test-rosbag2-suite.py'), gyrf_exe, meson.project_source_root()],
    protocol: 'tap', suite: 'cli', timeout: 300)
  test('cli-stamps', python3,
    args: [files('test-stamps.py'), gyrf_exe, meson.project_source_root()],
    protocol: 'tap', suite: 'cli', timeout: 300)
  # The hostile files of issue 35 (crafted bags, FIFOs, symlinks, budgets).
  # With the Python module built, its reader and batch are attacked too.
  hostile_py = python3
  hostile_env = []
  hostile_depends = []
  if python_binding_dir != ''
    hostile_py = python_binding_py
    hostile_env = ['PYTHONPATH=' + python_binding_dir, 'LD_LIBRARY_PATH=' + meson.project_build_root() / 'src']
    hostile_depends = python_binding_targets
  endif
  test('cli-hostile', hostile_py,
    args: [files('test-hostile.py'), gyrf_exe, meson.project_source_root()],
    env: hostile_env, depends: hostile_depends,
    protocol: 'tap', suite: 'cli', timeout: 600)
  test('cli-bags', python3,
    args: [files('test-bags.py'), gyrf_exe, meson.project_source_root(), meson.project_build_root()],
    protocol: 'tap', suite: 'cli', timeout: 300)
  # PX4 ULog logs through the commands, against pyulog's and @foxglove/ulog's readings.
  test('cli-ulog', python3,
    args: [files('test-ulog.py'), gyrf_exe, meson.project_source_root()],
    protocol: 'tap', suite: 'cli', timeout: 300)
  # gyrf monitor on real recordings (halves) and a replayed flight log.
  test('cli-monitor', python3,
    args: [files('test-monitor.py'), gyrf_exe, meson.project_source_root()],
    protocol: 'tap', suite: 'cli', timeout: 300)
  # ArduPilot DataFlash logs through the commands, against pymavlink DFReader's readings.
  test('cli-dataflash', python3,
    args: [files('test-dataflash.py'), gyrf_exe, meson.project_source_root()],
    protocol: 'tap', suite: 'cli', timeout: 300)
endif
# 203 units of a synthetic lot (about 15 s to write, 3 s per batch run).
test('cli-batch', python3,
  args: [files('test-batch.py'), gyrf_exe, meson.project_source_root() / 'tests' / 'fixtures', meson.project_source_root()],
  priority: 5, # among the longest: started early
  protocol: 'tap', suite: 'cli', timeout: 600)
test('cli-imu', python3,
  args: [files('test-imu.py'), gyrf_exe, meson.project_source_root() / 'tests' / 'fixtures'],
  protocol: 'tap', suite: 'cli', timeout: 600)
# ORB-SLAM3's and Basalt's files read by OpenCV FileStorage and a JSON parser.
test('cli-imu-formats', python3,
  args: [files('test-imu-formats.py'), gyrf_exe, meson.project_source_root()],
  protocol: 'tap', suite: 'cli', timeout: 300)
# The text reader's block pipeline: 3e6-row files, faults at known deep lines, .gz cut short.
test('cli-reader', python3,
  args: [files('test-reader.py'), gyrf_exe],
  protocol: 'tap', suite: ['cli', 'threads'], timeout: 900)
# Every threaded path (reader pipeline, two-halves pre-treatment and ML,
# threaded OADEV, batch workers, the Monte Carlo pool) on inputs just above
# its threshold: CI runs the suite `threads` under ThreadSanitizer.
test('cli-threads', python3,
  args: [files('test-threads.py'), gyrf_exe],
  protocol: 'tap', suite: ['cli', 'threads'], timeout: 600)
# The report pages in a real browser (Debian's chromium, headless, through
# chromedriver and python3-selenium); a skip with a message without them.
test('cli-report-browser', python3,
  args: [files('test-report-browser.py'), gyrf_exe, meson.project_source_root()],
  protocol: 'tap', suite: 'cli', timeout: 300)
