# Fuzz targets (libFuzzer entry points) and their committed corpora, replayed
# on every build by a plain driver; tests/fuzz/run-libfuzzer.sh fuzzes them
# with clang's libFuzzer.
foreach target : ['protocols', 'iio_type']
  replay = executable('fuzz-replay-' + target, 'fuzz_' + target + '.cpp', 'replay.cpp',
    dependencies: [gyrf_core_dep])
  test('fuzz-corpus-' + target, replay, args: [meson.current_source_dir() / 'corpus' / target],
    suite: 'unit')
endforeach
