cli11_dep = dependency('CLI11', required: get_option('tool'))
json_dep = dependency('nlohmann_json', version: '>= 3.9', required: get_option('tool'))
zlib_dep = dependency('zlib', required: get_option('tool'))
# yaml-cpp reads gyrf batch's limits files.
yaml_dep = dependency('yaml-cpp', required: get_option('tool'))
# Plots are the tool's alone (the library never links PLplot).
plplot_dep = dependency('plplot', required: get_option('plots'))
tool_args = plplot_dep.found() ? ['-DGYRF_HAVE_PLPLOT'] : []
# Where `gyrf demo` finds the bundled recording (installed, or the source tree).
# (An uninstalled build finds the source tree's data/ from the executable's
# place, demo.cpp: no absolute build path is compiled in.)
tool_args += ['-DGYRF_DATA_INSTALL_DIR="@0@"'.format(get_option('prefix') / get_option('datadir') / 'gyrf')]

if cli11_dep.found() and json_dep.found() and zlib_dep.found() and yaml_dep.found()
  # A folder per concern: commands/ (one file per subcommand family), input/
  # (text recordings, bags, time stamps), output/ (plots, file sets, JSON
  # pieces), library/ (thin wrappers of the C API's handles and tables).
  gyrf_exe = executable('gyrf',
    'main.cpp',
    'commands/identify.cpp', 'commands/allan.cpp', 'commands/estimate_cmds.cpp', 'commands/paper.cpp',
    'commands/demo.cpp', 'commands/live_cmds.cpp', 'commands/info.cpp', 'commands/imu.cpp', 'commands/batch.cpp',
    'commands/batch_unit.cpp', 'commands/batch_journal.cpp',
    'input/input.cpp', 'input/input_options.cpp', 'input/bag_input.cpp', 'input/time_grid.cpp',
    'output/plot.cpp', 'output/file_set.cpp',
    'library/imu_characterisation.cpp', 'library/batch_lot.cpp',
    cpp_args: tool_args,
    # The installed headers only: nothing of the library's internals.
    include_directories: include_directories('.', 'commands', 'input', 'output', 'library'),
    dependencies: [gyrf_dep, cli11_dep, json_dep, zlib_dep, yaml_dep, plplot_dep, dependency('threads')],
    install: true)
endif

# The bundled default recording, installed beside the tool.
install_data(meson.project_source_root() / 'data' / 'mpu6050-imucal-7min.csv.gz',
  meson.project_source_root() / 'data' / 'README.md',
  meson.project_source_root() / 'data' / 'LICENSE.mpu6050-imucal',
  install_dir: get_option('datadir') / 'gyrf')
