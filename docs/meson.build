# docs/: Markdown guides installed as they are, and the gyrf(1) man page built
# from its scdoc source (needs scdoc; without it the page is not built).
install_data('method.md', 'identify.md', 'allan.md', 'estimators.md', 'bindings.md', 'cli.md', 'paper.md', 'sources.md', 'abi.md', 'performance.md', 'bags.md', 'imu-params.md', 'fleet.md', 'reports.md', 'monitor.md',
  install_dir: get_option('datadir') / 'doc' / 'libgyrf')
scdoc = find_program('scdoc', required: false)
if scdoc.found() and get_option('tool').allowed()
  gyrf_man = custom_target('gyrf.1',
    input: 'gyrf.1.scd',
    output: 'gyrf.1',
    command: [scdoc],
    feed: true,
    capture: true,
    build_by_default: true,
    install: true,
    install_dir: get_option('mandir') / 'man1')
endif
