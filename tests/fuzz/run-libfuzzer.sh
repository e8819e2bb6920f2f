#!/bin/bash
# Fuzzes a target with clang's libFuzzer (+ ASan, UBSan) and adds what it finds
# to the committed corpus. usage: tests/fuzz/run-libfuzzer.sh TARGET SECONDS
#   TARGET: protocols | iio_type | text_reader | mcap | rosbag1 | msg_decode | ulog | dataflash
#   (needs clang from Debian: apt-get install clang; text_reader also zlib1g-dev,
#   the bag targets libzstd-dev liblz4-dev libbz2-dev zlib1g-dev)
set -euo pipefail
cd "$(dirname "$0")/../.."
target=$1; seconds=${2:-60}
out=$(mktemp -d)
max_len=4096
if [ "$target" = text_reader ]; then
    ff=""; [ -f /usr/include/fast_float/fast_float.h ] && ff=-DGYRF_HAVE_FAST_FLOAT
    clang++ -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -Isrc/core $ff -pthread \
        tests/fuzz/fuzz_text_reader.cpp src/core/text/text_recording.cpp src/core/time/stamp_grid.cpp -lz -o "$out/fuzz"
elif [ "$target" = mcap ] || [ "$target" = rosbag1 ] || [ "$target" = msg_decode ]; then
    max_len=65536
    # GYRF_FUZZ_MUTATOR: the structure-aware mutation of definitions
    # (definition_mutator.hpp) beside libFuzzer's byte mutations.
    clang++ -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -Isrc/core -Itests/fuzz \
        -DGYRF_FUZZ_MUTATOR=1 -DGYRF_HAVE_MCAP=1 -DGYRF_HAVE_ROSBAG1=1 -DGYRF_HAVE_ROSBAG2=0 -DGYRF_HAVE_ZSTD=1 -DGYRF_HAVE_LZ4=1 -DGYRF_HAVE_BZIP2=1 \
        "tests/fuzz/fuzz_$target.cpp" src/core/bag/msg_schema.cpp src/core/bag/msg_decode.cpp src/core/bag/compression.cpp \
        src/core/bag/mcap.cpp src/core/bag/rosbag1.cpp src/core/bag/imu_reader.cpp -lz -lzstd -llz4 -lbz2 -o "$out/fuzz"
elif [ "$target" = ulog ]; then
    max_len=65536
    clang++ -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -Isrc/core \
        tests/fuzz/fuzz_ulog.cpp src/core/bag/ulog.cpp src/core/bag/ulog_imu.cpp -o "$out/fuzz"
elif [ "$target" = dataflash ]; then
    max_len=65536
    clang++ -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -Isrc/core \
        tests/fuzz/fuzz_dataflash.cpp src/core/bag/dataflash.cpp src/core/bag/dataflash_imu.cpp -o "$out/fuzz"
else
    clang++ -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -Isrc/core \
        "tests/fuzz/fuzz_$target.cpp" src/core/source/decode/protocols.cpp src/core/source/decode/iio_scan.cpp -o "$out/fuzz"
fi
mkdir -p "$out/new"
"$out/fuzz" -max_total_time="$seconds" -max_len="${max_len:-4096}" -close_fd_mask=2 -rss_limit_mb=2560 -timeout=10 "$out/new" "tests/fuzz/corpus/$target" 2>&1 | tail -n 5
# Keep a minimal set: merge the new finds into the committed corpus.
"$out/fuzz" -merge=1 "tests/fuzz/corpus/$target" "$out/new" 2>&1 | tail -n 1
rm -rf "$out"
