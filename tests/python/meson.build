c_reference = executable('c_reference', 'c_reference.c', dependencies: gyrf_dep)
test('python-bindings', python_binding_py,
  args: [files('test_bindings.py'), c_reference],
  env: ['PYTHONPATH=' + python_binding_dir, 'LD_LIBRARY_PATH=' + meson.project_build_root() / 'src'],
  depends: [c_reference] + python_binding_targets,
  # The longest test of the plain suite (about 3 min, one core): started
  # first, so that the others run beside it.
  priority: 10,
  protocol: 'tap', suite: 'bindings', timeout: 600)
# The lot table three ways: thread pool, a Dask LocalCluster of two workers, gyrf batch.
if get_option('tool').allowed()
  test('python-batch', python_binding_py,
    args: [files('test_batch.py'), gyrf_exe, meson.project_source_root() / 'tests' / 'fixtures'],
    env: ['PYTHONPATH=' + python_binding_dir, 'LD_LIBRARY_PATH=' + meson.project_build_root() / 'src'],
    depends: python_binding_targets,
    protocol: 'tap', suite: 'bindings', timeout: 600)
endif
# gyrf.imu_params and gyrf imu: the same bytes in every format, the same refusals.
if get_option('tool').allowed()
  test('python-imu-cli', python_binding_py,
    args: [files('test_imu_cli.py'), gyrf_exe, meson.project_source_root()],
    env: ['PYTHONPATH=' + python_binding_dir, 'LD_LIBRARY_PATH=' + meson.project_build_root() / 'src'],
    depends: python_binding_targets,
    protocol: 'tap', suite: 'bindings', timeout: 300)
endif
# gyrf.Monitor and gyrf monitor: the same windows and events.
if get_option('tool').allowed()
  test('python-monitor-cli', python_binding_py,
    args: [files('test_monitor_cli.py'), gyrf_exe, meson.project_source_root()],
    env: ['PYTHONPATH=' + python_binding_dir, 'LD_LIBRARY_PATH=' + meson.project_build_root() / 'src'],
    depends: python_binding_targets,
    protocol: 'tap', suite: 'bindings', timeout: 300)
endif
# One stamp grid: Python and the tool agree on every simulated class.
if get_option('tool').allowed()
  test('python-stamp-grid', python_binding_py,
    args: [files('test_stamp_grid.py'), gyrf_exe],
    env: ['PYTHONPATH=' + python_binding_dir, 'LD_LIBRARY_PATH=' + meson.project_build_root() / 'src'],
    depends: python_binding_targets,
    protocol: 'tap', suite: 'bindings', timeout: 120)
endif
# Coverage of the noise terms' 68 % intervals over 300 synthetic seeds.
test('python-noise-coverage', python_binding_py,
  args: [files('test_noise_coverage.py')],
  env: ['PYTHONPATH=' + python_binding_dir, 'LD_LIBRARY_PATH=' + meson.project_build_root() / 'src'],
  depends: python_binding_targets,
  protocol: 'tap', suite: 'bindings', timeout: 300)
# gyrf batch and gyrf.batch on the files they once disagreed on (issue 36).
if get_option('tool').allowed()
  test('python-cli-agree', python_binding_py,
    args: [files('test_agree.py'), gyrf_exe],
    env: ['PYTHONPATH=' + python_binding_dir, 'LD_LIBRARY_PATH=' + meson.project_build_root() / 'src'],
    depends: python_binding_targets,
    protocol: 'tap', suite: 'bindings', timeout: 300)
endif
