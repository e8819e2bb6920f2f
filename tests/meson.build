fixture_dir = meson.current_source_dir() / 'fixtures'
test_env = environment()
test_env.set('CMOCKA_MESSAGE_OUTPUT', 'TAP')

api_tests = {
  'common': 'api/test_common.c',
  'ar': 'api/test_ar.c',
  'allan': 'api/test_allan.c',
  'estimator': 'api/test_estimator.c',
}
foreach name, src : api_tests
  exe = executable('test-' + name, src,
    c_args: ['-DGYRF_FIXTURE_DIR="' + fixture_dir + '"'],
    dependencies: [gyrf_dep, cmocka_dep, cc.find_library('m', required: false)])
  test(name, exe, env: test_env, protocol: 'tap', suite: 'api', timeout: 300)
endforeach

core_test = executable('test-core', 'unit/test_core.cpp',
  dependencies: [gyrf_core_dep, cmocka_dep])
test('core', core_test, env: test_env, protocol: 'tap', suite: 'unit')

# Tests against the team's shared reference collection (beside the project root).
shared_dir = meson.project_source_root() / '..' / 'shared'
zlib_test_dep = dependency('zlib')
allan_ref = executable('test-allan-reference', 'api/test_allan_reference.c',
  c_args: ['-DGYRF_SHARED_DIR="' + shared_dir + '"'],
  dependencies: [gyrf_dep, cmocka_dep, zlib_test_dep, cc.find_library('m', required: false)])
test('allan-reference', allan_ref, env: test_env, protocol: 'tap', suite: 'api', timeout: 600)

subdir('abi')
if get_option('tool').allowed() and is_variable('gyrf_exe')
  subdir('cli')
endif
