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
