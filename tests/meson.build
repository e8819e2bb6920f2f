fixture_dir = meson.current_source_dir() / 'fixtures'
test_env = environment()
test_env.set('CMOCKA_MESSAGE_OUTPUT', 'TAP')

api_tests = {
  'common': 'api/test_common.c',
  'ar': 'api/test_ar.c',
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

subdir('abi')
if get_option('tool').allowed() and is_variable('gyrf_exe')
  subdir('cli')
endif
