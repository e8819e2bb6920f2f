benchmark_dep = dependency('benchmark', required: get_option('bench'))
if benchmark_dep.found()
  bench_allan = executable('bench-allan', 'bench_allan.cpp',
    dependencies: [gyrf_dep, benchmark_dep],
    cpp_args: ['-O3'],
    install: false)
endif
if benchmark_dep.found()
  bench_estimators = executable('bench-estimators', 'bench_estimators.cpp',
    dependencies: [gyrf_dep, benchmark_dep],
    cpp_args: ['-O3'],
    install: false)
endif
if benchmark_dep.found()
  bench_monitor = executable('bench-monitor', 'bench_monitor.cpp',
    dependencies: [gyrf_dep, benchmark_dep],
    cpp_args: ['-O3'],
    install: false)
endif
if benchmark_dep.found() and have_mcap and have_rosbag1 and zstd_dep.found()
  bench_bags = executable('bench-bags', 'bench_bags.cpp',
    dependencies: [gyrf_dep, benchmark_dep, zlib_lib, zstd_dep],
    cpp_args: ['-O3'],
    install: false)
endif
