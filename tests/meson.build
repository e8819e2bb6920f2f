fixture_dir = meson.current_source_dir() / 'fixtures'
test_env = environment()
test_env.set('CMOCKA_MESSAGE_OUTPUT', 'TAP')

api_tests = {
  'common': 'api/test_common.c',
  'ar': 'api/test_ar.c',
  'allan': 'api/test_allan.c',
  'estimator': 'api/test_estimator.c',
  'state-space': 'api/test_state_space.c',
  'stamp-grid': 'api/test_stamp_grid.c',
  'lot': 'api/test_lot.c',
}
foreach name, src : api_tests
  exe = executable('test-' + name, src,
    c_args: ['-DGYRF_FIXTURE_DIR="' + fixture_dir + '"'],
    dependencies: [gyrf_dep, cmocka_dep, cc.find_library('m', required: false)])
  test(name, exe, env: test_env, protocol: 'tap', suite: 'api', timeout: 300)
endforeach
source_test = executable('test-source', 'api/test_source.c',
  c_args: ['-D_GNU_SOURCE'],
  dependencies: [gyrf_dep, cmocka_dep, cc.find_library('util'), dependency('threads'),
                 cc.find_library('m', required: false)])
test('source', source_test, env: test_env, protocol: 'tap', suite: ['api', 'threads'], timeout: 120)
# The text reader and a lot's unit discovery, on files written here with stdio and zlib.
recording_test = executable('test-recording', 'api/test_recording.c',
  c_args: ['-D_GNU_SOURCE'],
  dependencies: [gyrf_dep, cmocka_dep, dependency('zlib'), cc.find_library('m', required: false)])
test('recording', recording_test, env: test_env, protocol: 'tap', suite: ['api', 'threads'], timeout: 120)

core_test = executable('test-core', 'unit/test_core.cpp',
  dependencies: [gyrf_core_dep, cmocka_dep])
test('core', core_test, env: test_env, protocol: 'tap', suite: 'unit')
particles_test = executable('test-particles', 'unit/test_particles.cpp',
  dependencies: [gyrf_core_dep, cmocka_dep])
test('particles', particles_test, env: test_env, protocol: 'tap', suite: 'unit', timeout: 300)
# The ULog reader against pyulog's and @foxglove/ulog's readings of PX4's own logs.
ulog_test = executable('test-ulog', 'unit/test_ulog.cpp',
  cpp_args: ['-DGYRF_ULOG_DIR="' + fixture_dir / 'ulog' + '"'],
  dependencies: [gyrf_core_dep, cmocka_dep])
test('ulog', ulog_test, env: test_env, protocol: 'tap', suite: 'unit')
# The DataFlash reader against pymavlink DFReader's readings of ArduPilot logs.
dataflash_test = executable('test-dataflash', 'unit/test_dataflash.cpp',
  cpp_args: ['-DGYRF_DATAFLASH_DIR="' + fixture_dir / 'dataflash' + '"'],
  dependencies: [gyrf_core_dep, cmocka_dep])
test('dataflash', dataflash_test, env: test_env, protocol: 'tap', suite: 'unit')
# The all-tau OADEV sums by FFT against the direct sums (long double), on real records too.
all_tau_test = executable('test-all-tau', 'unit/test_all_tau.cpp',
  cpp_args: ['-DGYRF_DATA_DIR="' + meson.project_source_root() / 'data' + '"',
             '-DGYRF_REFERENCE_DIR="' + meson.current_source_dir() / 'reference' / 'allan' + '"'],
  dependencies: [gyrf_core_dep, cmocka_dep, dependency('zlib')])
test('all-tau', all_tau_test, env: test_env, protocol: 'tap', suite: ['unit', 'threads'], timeout: 300)
sources_test = executable('test-sources', 'unit/test_sources.cpp',
  dependencies: [gyrf_core_dep, cmocka_dep])
test('sources', sources_test, env: test_env, protocol: 'tap', suite: 'unit')
if any_bag
  bags_test = executable('test-bags', 'unit/test_bags.cpp',
    cpp_args: ['-DGYRF_BAG_DIR="' + fixture_dir / 'bags' + '"'],
    dependencies: [gyrf_core_dep, cmocka_dep])
  test('bags', bags_test, env: test_env, protocol: 'tap', suite: 'unit', timeout: 120)
  # The MCAP suite's own files, through the C API (needs nlohmann-json for
  # the expectations, and the MCAP reader).
  conformance_json = dependency('nlohmann_json', required: false)
  if conformance_json.found() and have_mcap
    mcap_conformance_test = executable('test-mcap-conformance', 'unit/test_mcap_conformance.cpp',
      cpp_args: ['-DGYRF_CONFORMANCE_DIR="' + fixture_dir / 'mcap-conformance' / 'data' + '"'],
      dependencies: [gyrf_dep, cmocka_dep, conformance_json])
    test('mcap-conformance', mcap_conformance_test, env: test_env, protocol: 'tap', suite: 'unit', timeout: 120)
  endif
  bag_source_test = executable('test-bag-source', 'api/test_bag_source.c',
    c_args: ['-D_GNU_SOURCE', '-DGYRF_BAG_DIR="' + fixture_dir / 'bags' + '"'],
    dependencies: [gyrf_dep, cmocka_dep])
  test('bag-source', bag_source_test, env: test_env, protocol: 'tap', suite: 'api', timeout: 120)
endif
iio_test = executable('test-iio-device', 'unit/test_iio_device.cpp',
  dependencies: [gyrf_core_dep, cmocka_dep, dependency('threads')])
test('iio-device', iio_test, env: test_env, protocol: 'tap', suite: ['unit', 'threads'], timeout: 120)
subdir('fuzz')

# Tests against the Allan reference collection in tests/reference (sources and
# licences in its README). The non-free ADIS16405 recordings are read only
# from the folder GYRF_EXTRA_DATA names; without it that case is skipped.
reference_dir = meson.current_source_dir() / 'reference'
zlib_test_dep = dependency('zlib')
allan_ref = executable('test-allan-reference', 'api/test_allan_reference.c',
  c_args: ['-DGYRF_REFERENCE_DIR="' + reference_dir + '"'],
  dependencies: [gyrf_dep, cmocka_dep, zlib_test_dep, cc.find_library('m', required: false)])
test('allan-reference', allan_ref, env: test_env, protocol: 'tap', suite: 'api', timeout: 600)
test('allan-adis16405', allan_ref, args: ['adis'], suite: 'api', timeout: 300)
if run_command('sh', '-c', 'test -n "$GYRF_EXTRA_DATA"', check: false).returncode() != 0
  message('allan-adis16405 will be skipped: GYRF_EXTRA_DATA (the folder holding adis16405-calgary/, non-free data) is not set')
endif

# The health monitor measured by simulation (false alarms over 100 h, detection times).
monitor_test = executable('test-monitor', 'api/test_monitor.cpp',
  dependencies: [gyrf_dep, cmocka_dep])
test('monitor', monitor_test, env: test_env, protocol: 'tap', suite: 'api', timeout: 600)

# docs/monitor.md's C example, built and run: the monitor beside an estimator.
example_monitor = executable('example-monitor', '../docs/examples/monitor_beside_estimator.c',
  dependencies: [gyrf_dep, cc.find_library('m', required: false)])
test('example-monitor', example_monitor, env: test_env, suite: 'api')

threads_dep = dependency('threads')
threads_test = executable('test-estimator-threads', 'api/test_estimator_threads.c',
  c_args: ['-DGYRF_FIXTURE_DIR="' + fixture_dir + '"'],
  dependencies: [gyrf_dep, cmocka_dep, threads_dep, cc.find_library('m', required: false)])
test('estimator-threads', threads_test, env: test_env, protocol: 'tap', suite: 'threads', timeout: 300)
allan_threads_test = executable('test-allan-threads', 'api/test_allan_threads.c',
  dependencies: [gyrf_dep, cmocka_dep, cc.find_library('m', required: false)])
test('allan-threads', allan_threads_test, env: test_env, protocol: 'tap', suite: ['api', 'threads'], timeout: 300)
# Counting malloc interposition clashes with the sanitizers' own.
if get_option('b_sanitize') == 'none'
  noalloc_test = executable('test-estimator-noalloc', 'api/test_estimator_noalloc.c',
    dependencies: [gyrf_dep, cmocka_dep, cc.find_library('m', required: false)])
  test('estimator-noalloc', noalloc_test, env: test_env, protocol: 'tap', suite: 'api')
endif

subdir('abi')
if get_option('tool').allowed() and is_variable('gyrf_exe')
  if python3.found()
    subdir('cli')
  else
    warning('the CLI tests need a Python with numpy: left out')
  endif
endif
if python_binding_dir != ''
  subdir('python')
endif
if octave_binding_dir != '' and octave_cli.found()
  subdir('octave')
endif
