# The gyrf Octave module (gyrf.oct) from the same SWIG interface.
octave_dep = dependency('octinterp', required: get_option('octave'))
if octave_dep.found()
  octave_wrap = custom_target('gyrf-octave-swig',
    input: swig_interface,
    output: 'gyrf_octave_wrap.cpp',
    depend_files: swig_depends,
    command: [swig, '-octave', '-c++', swig_includes, '-o', '@OUTPUT@', '@INPUT@'])
  octave_module = shared_module('gyrf', octave_wrap,
    name_prefix: '', name_suffix: 'oct',
    dependencies: [octave_dep, gyrf_dep],
    cpp_args: ['-Wno-unused-parameter', '-Wno-pedantic', '-Wno-missing-field-initializers',
               '-Wno-deprecated-declarations', '-Wno-cast-function-type'],
    install: true,
    install_dir: get_option('libdir') / 'octave' / 'site' / 'oct')
  octave_binding_dir = meson.current_build_dir()
endif
