inc = include_directories('../include', '.')
core_inc = include_directories('core')

# The C++ core: a static, position-independent library the shared/static
# libgyrf and the unit tests link. It sees Eigen; nothing installed does.
core_sources = files(
  'core/util/distributions.cpp',
  'core/util/minimize.cpp',
  'core/filter/kalman_ar.cpp',
  'core/ar/pretreat.cpp',
  'core/ar/estimators.cpp',
  'core/ar/diagnostics.cpp',
  'core/ar/identify.cpp',
  'core/ar/ar_families.cpp',
  'core/allan/octave_chain.cpp',
  'core/allan/all_tau.cpp',
  'core/util/autocorrelation.cpp',
  'core/allan/statistics.cpp',
  'core/allan/confidence.cpp',
  'core/allan/noise_terms.cpp',
  'core/allan/stream.cpp',
  'core/allan/analysis.cpp',
  'core/filter/resample.cpp',
  'core/filter/drift_filters.cpp',
  'core/filter/methods.cpp',
  'core/filter/estimator.cpp',
  'core/filter/noise_model.cpp',
  'core/source/decode/iio_scan.cpp',
  'core/source/decode/protocols.cpp',
  'core/source/device/iio_device.cpp',
  'core/source/device/serial_port.cpp',
  'core/source/decode/source_uri.cpp',
  'core/source/source.cpp',
  'core/time/stamp_grid.cpp',
  'core/time/stamp_figures.cpp',
  'core/imu/closed_loop_sim.cpp',
  'core/imu/axis_characterisation.cpp',
  'core/imu/imu_characterisation.cpp',
  'core/imu/param_formats.cpp',
  'core/imu/sensor_axis.cpp',
  'core/bag/ulog.cpp',
  'core/bag/ulog_imu.cpp',
  'core/bag/dataflash.cpp',
  'core/bag/dataflash_imu.cpp',
  'core/report/html_page.cpp',
  'core/report/imu_report.cpp',
  'core/report/lot_report.cpp',
  'core/report/markup.cpp',
  'core/report/svg_plot.cpp',
  'core/monitor/baseline.cpp',
  'core/monitor/term_test.cpp',
  'core/monitor/monitor.cpp',
  'core/imu/formats/file_text.cpp',
  'core/imu/formats/kalibr.cpp',
  'core/imu/formats/vins.cpp',
  'core/imu/formats/matlab.cpp',
  'core/imu/formats/json_summary.cpp',
  'core/imu/formats/orbslam3.cpp',
  'core/imu/formats/basalt.cpp',
  'core/imu/formats/px4.cpp',
  'core/imu/formats/ardupilot.cpp',
  'core/imu/formats/ekf_discrete.cpp',
  'core/lot/lot_limits.cpp',
  'core/lot/lot_analysis.cpp',
  'core/lot/lot_units.cpp',
  'core/bag/bag_formats.cpp',
  'core/text/text_recording.cpp',
)
# The JSON parameter files (core/imu/formats) are written with nlohmann-json
# (header-only: nothing is linked, nothing reaches the installed headers).
# (Meson's pkgconfig module lists it in gyrf.pc's Requires.private although
# only its headers are used: libgyrf-dev depends on nlohmann-json3-dev for it.)
core_json_dep = dependency('nlohmann_json', version: '>= 3.9')
# A lot's limits file (core/lot) is YAML, read with yaml-cpp.
core_yaml_dep = dependency('yaml-cpp')

# Bag readers, each behind its feature: a build without them has none of
# these dependencies. The MCAP and ROS 1 parsers are pure code over bytes.
bag_deps = []
bag_args = []
# zlib inflates gzip text recordings (core/text) in every build, and MCAP's
# compressed chunks where that reader is built.
zlib_lib = dependency('zlib')
have_mcap = get_option('mcap').allowed()
sqlite_dep = dependency('sqlite3', required: get_option('rosbag2'))
have_rosbag2 = get_option('rosbag2').allowed() and sqlite_dep.found()
have_rosbag1 = get_option('rosbag1').allowed()
any_bag = have_mcap or have_rosbag1 or have_rosbag2
zstd_dep = dependency('libzstd', required: get_option('zstd').require(any_bag))
lz4_dep = dependency('liblz4', required: get_option('lz4').require(have_mcap or have_rosbag1))
bz2_dep = cxx.find_library('bz2', has_headers: ['bzlib.h'], required: get_option('bzip2').require(have_rosbag1))
foreach pair : [['MCAP', have_mcap], ['ROSBAG1', have_rosbag1], ['ROSBAG2', have_rosbag2],
                ['ZSTD', zstd_dep.found()], ['LZ4', lz4_dep.found()], ['BZIP2', bz2_dep.found()]]
  bag_args += '-DGYRF_HAVE_@0@=@1@'.format(pair[0], pair[1] ? 1 : 0)
endforeach
if any_bag
  core_sources += files(
    'core/bag/msg_schema.cpp',
    'core/bag/msg_decode.cpp',
    'core/bag/compression.cpp',
    'core/bag/mcap.cpp',
    'core/bag/rosbag1.cpp',
    'core/bag/imu_reader.cpp',
    'core/bag/open_bag.cpp',
    'core/bag/ulog_container.cpp',
    'core/bag/dataflash_container.cpp',
    'core/bag/buffered_imu_stream.cpp',
  )
  if have_rosbag2
    core_sources += files('core/bag/rosbag2_sqlite.cpp')
  endif
  foreach d : [sqlite_dep, zstd_dep, lz4_dep, bz2_dep]
    if d.found()
      bag_deps += d
    endif
  endforeach
endif
bag_args += '-DGYRF_HAVE_BAGS=@0@'.format(any_bag ? 1 : 0)
summary({'MCAP': have_mcap, 'ROS 1 bags': have_rosbag1, 'ROS 2 SQLite bags': have_rosbag2,
         'zstd': zstd_dep.found(), 'lz4': lz4_dep.found(), 'bz2': bz2_dep.found()}, section: 'Bag readers')
# -fopenmp-simd: honour `#pragma omp simd` (vectorised reductions in the hot
# Allan loops) without linking any OpenMP runtime.
# -fno-trapping-math: FP traps are never enabled here; without it GCC will not
# if-convert the compares in those loops (the particle weight pass stayed scalar).
core_args = cxx.get_supported_arguments('-fopenmp-simd', '-fno-trapping-math') + bag_args
# fast_float (header-only, libfast-float-dev) parses the numbers of text
# recordings (core/text); without it the reader falls back to strtod.
if cxx.has_header('fast_float/fast_float.h')
  core_args += ['-DGYRF_HAVE_FAST_FLOAT']
endif
# The exact likelihood runs a long record's steady filter as two halves in two threads.
threads_dep = dependency('threads')
gyrf_core = static_library('gyrf-core', core_sources, version_h,
  include_directories: [inc, core_inc],
  cpp_args: core_args,
  dependencies: [eigen_dep, boost_dep, threads_dep, core_json_dep, core_yaml_dep, zlib_lib] + bag_deps,
  pic: true,
  gnu_symbol_visibility: 'hidden',
  install: false)
gyrf_core_dep = declare_dependency(
  link_with: gyrf_core,
  include_directories: [inc, core_inc],
  compile_args: bag_args,
  sources: version_h,
  dependencies: [eigen_dep, boost_dep, threads_dep, core_json_dep, core_yaml_dep, zlib_lib] + bag_deps)

api_sources = files('api/common.cpp', 'api/ar.cpp', 'api/allan.cpp', 'api/estimator.cpp', 'api/source.cpp', 'api/time.cpp',
  'api/imu.cpp', 'api/lot.cpp', 'api/recording.cpp', 'api/monitor.cpp')
map_file = meson.current_source_dir() / 'libgyrf.map'

libgyrf = both_libraries('gyrf', api_sources, version_h,
  include_directories: [inc, core_inc],
  cpp_args: ['-DGYRF_BUILDING_LIBRARY'] + bag_args,
  dependencies: [eigen_dep, boost_dep, threads_dep, core_json_dep, core_yaml_dep, zlib_lib] + bag_deps,
  link_whole: gyrf_core,
  gnu_symbol_visibility: 'hidden',
  link_args: cxx.get_supported_link_arguments('-Wl,--version-script=' + map_file, '-Wl,--no-undefined'),
  link_depends: map_file,
  version: lib_version,
  soversion: abi_major,
  install: true)

gyrf_dep = declare_dependency(
  link_with: libgyrf.get_shared_lib(),
  include_directories: include_directories('../include'),
  sources: version_h)

pkg = import('pkgconfig')
pkg.generate(libgyrf,
  name: 'gyrf',
  filebase: 'gyrf',
  description: 'MEMS gyroscope random-drift modelling, filtering and Allan analysis',
  subdirs: [])
