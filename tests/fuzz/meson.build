# Fuzz targets (libFuzzer entry points) and their committed corpora, replayed
# on every build by a plain driver; tests/fuzz/run-libfuzzer.sh fuzzes them
# with clang's libFuzzer.
fuzz_targets = ['protocols', 'iio_type', 'ulog', 'dataflash']
if any_bag
  fuzz_targets += ['mcap', 'rosbag1', 'msg_decode']
endif
foreach target : fuzz_targets
  replay = executable('fuzz-replay-' + target, 'fuzz_' + target + '.cpp', 'replay.cpp',
    dependencies: [gyrf_core_dep])
  test('fuzz-corpus-' + target, replay, args: [meson.current_source_dir() / 'corpus' / target],
    suite: 'unit', timeout: 120)
endforeach

# The library's text reader (core/text), over a regular file: every input
# goes through the reader's block pipeline, its threads.
text_replay = executable('fuzz-replay-text_reader', 'fuzz_text_reader.cpp', 'replay.cpp',
  dependencies: [gyrf_core_dep])
test('fuzz-corpus-text_reader', text_replay, args: [meson.current_source_dir() / 'corpus' / 'text_reader'],
  suite: ['unit', 'threads'], timeout: 120)
