# SWIG bindings: one interface (swig/gyrf.i), one subfolder per language.
swig = find_program('swig', 'swig4.0', required: get_option('python').enabled() or get_option('octave').enabled())
swig_interface = files('swig/gyrf.i')
# The wrappers are generated from the public headers too: a field or function
# added there must regenerate them.
swig_depends = files('swig/gyrf.i', 'swig/python-arrays.i', 'swig/octave-arrays.i') + public_headers
swig_includes = ['-I' + meson.project_source_root() / 'include', '-I' + meson.project_build_root() / 'include',
                 '-I' + meson.current_source_dir() / 'swig']
python_binding_dir = ''
octave_binding_dir = ''
python_binding_targets = []
octave_cli = find_program('octave-cli', required: false)
if swig.found()
  subdir('python/gyrf')
  subdir('octave')
endif
