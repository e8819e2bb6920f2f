test('octave-smoke', octave_cli,
  args: ['--no-gui', '--norc', '--quiet', '--eval',
         'addpath(\'' + octave_binding_dir + '\'); source(\'' + meson.current_source_dir() / 'smoke.m' + '\');'],
  env: ['LD_LIBRARY_PATH=' + meson.project_build_root() / 'src'],
  depends: octave_module,
  suite: 'bindings', timeout: 300)
