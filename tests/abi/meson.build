sh = find_program('sh')
sanitized = get_option('b_sanitize') != 'none'

test('symbols', sh,
  args: [files('check-symbols.sh'), libgyrf.get_shared_lib(), map_file, public_headers],
  suite: 'abi')

test('headers', sh,
  args: [files('check-headers.sh'), ' '.join(cc.cmd_array()), ' '.join(cxx.cmd_array()),
         meson.project_source_root() / 'include', meson.project_build_root() / 'include',
         public_headers, version_h],
  suite: 'abi')

# A sanitized library cannot be linked by an unsanitized consumer: the install
# check runs in the normal build only.
if not sanitized
  test('install-pkgconfig', sh,
    args: [files('check-install.sh'), meson.project_build_root(), ' '.join(cc.cmd_array()), files('consumer.c'),
           meson.project_source_root() / 'README.md', files('imu_from_bag.c'),
           meson.project_source_root() / 'tests' / 'fixtures' / 'bags' / 'imu_tools',
           is_variable('gyrf_exe') ? gyrf_exe.full_path() : '', files('imu_from_text.c'),
           meson.project_source_root()],
    suite: 'abi',
    # `meson test` builds only what tests depend on; installing needs every
    # installed target built.
    depends: [libgyrf.get_shared_lib(), libgyrf.get_static_lib()] + (is_variable('gyrf_exe') ? [gyrf_exe] : []) +
             (is_variable('gyrf_man') ? [gyrf_man] : []) + python_binding_targets +
             (is_variable('octave_module') ? [octave_module] : []),
    is_parallel: false,
    timeout: 120)
endif

# The ABI against the committed baseline (abi/; docs/abi.md says how to update
# it). abidw needs the library's DWARF, so only builds with debug info check.
abidw_prog = find_program('abidw', required: false)
abidiff_prog = find_program('abidiff', required: false)
abi_args = [libgyrf.get_shared_lib(), meson.project_source_root() / 'abi',
            abi_current.to_string(), abi_revision.to_string(), abi_age.to_string(),
            meson.project_source_root() / 'include' / 'gyrf', meson.project_build_root() / 'include' / 'gyrf']
if abidw_prog.found() and abidiff_prog.found() and get_option('debug') and not sanitized
  test('abi-baseline', sh, args: [files('check-abi.sh'), 'check'] + abi_args, suite: 'abi', timeout: 120)
  run_target('abi-baseline-update', command: [sh, files('check-abi.sh'), 'update'] + abi_args,
             depends: libgyrf.get_shared_lib())
elif not sanitized
  warning('ABI baseline check left out: needs abidw and abidiff (abigail-tools) and a build with debug info')
endif

# The fuzzed decoders stay free of system calls (src/core/source/decode/).
nm_prog = find_program('nm', required: false)
if nm_prog.found()
  test('pure-decoders', sh,
    args: [files('check-pure-decoders.sh'), nm_prog.full_path(), gyrf_core],
    depends: gyrf_core,
    suite: 'abi')
endif
