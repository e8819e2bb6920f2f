# The gyrf Python package: capi (SWIG-generated over the C API, numpy arrays)
# and __init__.py (the idiomatic layer). Built into this folder so that
# PYTHONPATH=<build>/bindings/python imports it from the build tree.
py = python3
if get_option('python').enabled() and not py.found()
  error('-Dpython=enabled needs a Python with numpy (see -Dpython_interpreter)')
endif
if py.found() and not get_option('python').disabled()
  py_dep = py.dependency(required: get_option('python'))
  numpy_inc = run_command(py, '-c', 'import numpy; print(numpy.get_include())', check: true).stdout().strip()
  if py_dep.found()
    capi_wrap = custom_target('gyrf-python-swig',
      input: swig_interface,
      output: ['capi_wrap.c', 'capi.py'],
      depend_files: swig_depends,
      command: [swig, '-python', swig_includes, '-I' + numpy_inc / 'numpy',
                '-outdir', '@OUTDIR@', '-o', '@OUTPUT0@', '@INPUT@'],
      install: true, install_dir: [false, py.get_install_dir() / 'gyrf'])
    python_ext = py.extension_module('_capi', capi_wrap[0],
      include_directories: [include_directories(numpy_inc)],
      dependencies: [py_dep, gyrf_dep],
      c_args: ['-Wno-unused-parameter', '-Wno-missing-field-initializers', '-Wno-pedantic',
               '-DNPY_NO_DEPRECATED_API=NPY_1_7_API_VERSION'],
      install: true, subdir: 'gyrf')
    fs = import('fs')
    python_init = [fs.copyfile('__init__.py'), fs.copyfile('imu.py'), fs.copyfile('batch.py'), fs.copyfile('monitor.py')]
    py.install_sources('__init__.py', 'imu.py', 'batch.py', 'monitor.py', subdir: 'gyrf')
    python_binding_dir = meson.current_build_dir() / '..'
    python_binding_py = py
    python_binding_targets = [python_ext, capi_wrap] + python_init
  endif
endif
