#!/bin/sh
# The byte decoders of src/core/source/decode/ and the bag parsers of
# src/core/bag/ (MCAP, ROS 1 bag, message definitions and decoding, chunk
# decompression: what the fuzzers cover) are pure code: none of their objects
# in the core library may call into the kernel's I/O (open, read, write,
# ioctl, poll, select, termios, sockets).
# usage: check-pure-decoders.sh NM CORE_LIB
set -eu
nm=$1 lib=$2
objs=$(ar t "$lib" | grep -E '_source_decode_|_bag_(msg_schema|msg_decode|mcap|rosbag1|compression)\.') ||
    { echo "FAIL: no decoder objects in $lib"; exit 1; }
fail=0
for o in $objs; do
    bad=$("$nm" -u "$lib" 2>/dev/null | awk -v o="$o" '/:$/ { cur = $0; sub(/:$/, "", cur) } cur == o { print $2 }' |
          grep -E '^(open|open64|openat|read|write|ioctl|poll|ppoll|select|pselect|tcgetattr|tcsetattr|socket|connect|recv|send|fopen|fopen64)(@.*)?$' || true)
    if [ -n "$bad" ]; then
        echo "FAIL: $o calls $(echo $bad | tr '\n' ' ')"
        fail=1
    else
        echo "ok: $o: no I/O calls"
    fi
done
exit $fail
