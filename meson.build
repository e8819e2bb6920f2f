project('libgyrf', ['c', 'cpp'],
  version: '0.12.0',
  license: 'MIT',
  meson_version: '>= 1.0.0',
  default_options: [
    'c_std=c11',
    'cpp_std=c++17',
    'warning_level=3',
    'buildtype=debugoptimized',
    'default_library=both',
  ])

# ABI version, kept apart from the project version (libtool-style C:R:A rules):
#  - interfaces added, none removed or changed: current+1, revision=0, age+1
#  - interfaces removed or changed:             current+1, revision=0, age=0
#  - only the implementation changed:           revision+1
# The SONAME major is current - age; it stays 0 until the first ABI break.
abi_current = 11
abi_revision = 0
abi_age = 11
abi_major = abi_current - abi_age
lib_version = '@0@.@1@.@2@'.format(abi_major, abi_age, abi_revision)

cc = meson.get_compiler('c')
cxx = meson.get_compiler('cpp')

# Eigen is header-only and internal. Handing it to the core as plain compile
# arguments (a dependency without a pkg-config name) keeps it out of the
# generated gyrf.pc: Meson would otherwise write `Requires.private: eigen3`.
eigen_pc = dependency('eigen3', version: '>= 3.3')
eigen_dep = declare_dependency(
  compile_args: ['-isystem', eigen_pc.get_variable(pkgconfig: 'prefix') / 'include' / 'eigen3'])
# Boost.Math (header-only) for the chi-squared and normal distributions.
boost_dep = dependency('boost', version: '>= 1.67')

version_parts = meson.project_version().split('.')
conf = configuration_data()
conf.set('GYRF_VERSION_MAJOR', version_parts[0])
conf.set('GYRF_VERSION_MINOR', version_parts[1])
conf.set('GYRF_VERSION_PATCH', version_parts[2])
conf.set_quoted('GYRF_VERSION_STRING', meson.project_version())

# One Python with numpy for the tests, the fixture scripts, the benchmarks'
# baseline and the bindings. By default the interpreter Meson itself runs
# under (Debian's /usr/bin one when Meson is Debian's), not the first python3
# on PATH, which may be a separate build without numpy.
pymod = import('python')
if get_option('python_interpreter') == ''
  python3 = pymod.find_installation(modules: ['numpy'], required: false)
else
  python3 = pymod.find_installation(get_option('python_interpreter'), modules: ['numpy'], required: false)
endif
if not python3.found()
  warning('no Python with numpy found: the Python-driven tests and bindings are left out')
endif
# Where scripts outside Meson (bench/run.sh) find the same interpreter.
configure_file(output: 'python-with-numpy.txt',
  configuration: {'PY': python3.found() ? python3.full_path() : ''},
  input: 'tools/python-with-numpy.txt.in')

subdir('include/gyrf')
subdir('src')

if get_option('tool').allowed()
  subdir('tools/gyrf')
endif

subdir('bindings')
subdir('docs')

if get_option('bench').allowed()
  subdir('bench')
endif

if get_option('tests').allowed()
  cmocka_dep = dependency('cmocka', required: get_option('tests'))
  if cmocka_dep.found()
    subdir('tests')
  endif
endif
