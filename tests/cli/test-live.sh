#!/bin/bash
# `gyrf devices`, `gyrf record`, `gyrf live` through their command lines. TAP.
# usage: test-live.sh GYRF PYTHON
set -u
gyrf=$(readlink -f "$1"); python=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/tap.sh"

# A recording with an Fs preamble, replayed at its own rate: record reproduces it exactly.
"$python" -c "
import random; random.seed(3)
with open('$tmp/rep.csv', 'w') as f:
    f.write('Fs,100\nrate\n')
    for _ in range(120): f.write(repr(random.gauss(0, 1)) + '\n')"
if "$gyrf" record "$tmp/rep.csv" --out "$tmp/rec.csv.gz" --quiet && "$python" - "$tmp/rep.csv" "$tmp/rec.csv.gz" <<'PY'
import gzip, sys
a = [float(x) for x in open(sys.argv[1]).read().split()[2:]]
lines = gzip.open(sys.argv[2], "rt").read().splitlines()
assert lines[0] == "Fs,100" and lines[2] == "t,rate"
b = [float(l.split(",")[1]) for l in lines[3:]]
t = [float(l.split(",")[0]) for l in lines[3:]]
assert a == b, (len(a), len(b))
assert all(abs(t[k] - k / 100) < 1e-12 for k in range(len(t)))
PY
then ok "record of a replayed file reproduces it exactly (120 samples, time stamps)"; else not_ok "record reproduces the file"; fi
# The recording reads back through gyrf itself (its Fs preamble gives the rate).
"$gyrf" allan "$tmp/rec.csv.gz" --column rate --json > "$tmp/a.json" && ok "gyrf reads its own recording" || not_ok "read back"

# SIGINT: the file is complete (valid gzip, whole rows, a prefix of the input).
"$python" -c "
import random; random.seed(4)
with open('$tmp/long.csv', 'w') as f:
    f.write('Fs,100\nrate\n')
    for _ in range(3000): f.write(repr(random.gauss(0, 1)) + '\n')"
# SIGINT once the first flush is on disk (1 s of rows at the file's 100 Hz),
# not after a nominal sleep: the file then holds at least those 100 rows.
"$gyrf" record "$tmp/long.csv" --out "$tmp/cut.csv.gz" --quiet &
pid=$!
for _ in $(seq 600); do [ -s "$tmp/cut.csv.gz" ] && break; sleep 0.1; done
sleep 0.5
kill -INT $pid
wait $pid
rc=$?
if [ "$rc" -eq 0 ] && gzip -t "$tmp/cut.csv.gz" && "$python" - "$tmp/long.csv" "$tmp/cut.csv.gz" <<'PY'
import gzip, sys
a = [float(x) for x in open(sys.argv[1]).read().split()[2:]]
rows = gzip.open(sys.argv[2], "rt").read().splitlines()[3:]
b = [float(r.split(",")[1]) for r in rows]
assert 100 <= len(b) < len(a) and b == a[:len(b)], len(b)
print(f"# SIGINT 0.5 s after the first flush: {len(b)} complete rows")
PY
then ok "SIGINT leaves a valid, complete compressed file (at least the first flush's 100 rows)"; else not_ok "SIGINT" "exit $rc"; fi
"$gyrf" record "$tmp/rep.csv" --out "$tmp/short.csv" --duration 0.5s --quiet
rows=$(($(wc -l < "$tmp/short.csv") - 3))
[ "$rows" -eq 50 ] && ok "--duration 0.5s at 100 Hz: 50 rows" || not_ok "--duration" "$rows rows"

# devices on a fake sysfs tree.
mkdir -p "$tmp/sys/iio:device0/buffer0" "$tmp/sys/iio:device1" "$tmp/sys/iio:device2"
echo bmi160 > "$tmp/sys/iio:device0/name"
for a in x y z; do echo 0 > "$tmp/sys/iio:device0/in_anglvel_${a}_raw"; done
echo 200 > "$tmp/sys/iio:device0/sampling_frequency"
echo "25 50 100 200 400" > "$tmp/sys/iio:device0/sampling_frequency_available"
echo adxl345 > "$tmp/sys/iio:device1/name"; echo 0 > "$tmp/sys/iio:device1/in_accel_x_raw"
echo adis16475 > "$tmp/sys/iio:device2/name"; echo 0 > "$tmp/sys/iio:device2/in_anglvel_z_raw"
"$gyrf" devices --sysfs "$tmp/sys" > "$tmp/dev.txt"
if grep -qE "^iio:device0 +bmi160 +xyz +200 +iio:bmi160 +25 50 100 200 400" "$tmp/dev.txt" && grep -qE "adis16475 +z " "$tmp/dev.txt" &&
   ! grep -q adxl345 "$tmp/dev.txt"; then ok "devices lists the gyros (name, channels, rates), not the accelerometer"
else not_ok "devices" "$(cat "$tmp/dev.txt")"; fi
"$gyrf" devices --sysfs "$tmp/sys" --json | "$python" -c "import json,sys; d=json.load(sys.stdin); assert [x['name'] for x in d]==['bmi160','adis16475'] and d[0]['axes']==['x','y','z'] and d[0]['source']=='iio:bmi160'" &&
    ok "devices --json" || not_ok "devices --json"

# live on a replayed file with a given model: one row per sample, the KF estimate.
"$gyrf" live "$tmp/rep.csv" --method kf --ar 0.5 --q 1 --r 1 --fast --quiet > "$tmp/live.csv"
[ "$(wc -l < "$tmp/live.csv")" -eq 121 ] && head -1 "$tmp/live.csv" | grep -qx "t,measurement0,estimate0,std0" &&
    ok "live: filtered drift, one row per sample" || not_ok "live" "$(head -3 "$tmp/live.csv")"
"$gyrf" live "$tmp/long.csv" --method rpf --calibrate 5s --fast --every 10 --quiet > "$tmp/live2.csv" &&
    [ "$(wc -l < "$tmp/live2.csv")" -eq 301 ] && ok "live: model identified on a 5 s calibration, --every 10" || not_ok "live --calibrate"

# Bad input: each a clear message, exit 2.
expect_fail "record: nonexistent IIO device" 2 "iio:nosuchgyro: IIO device \"nosuchgyro\": no such device" record "iio:nosuchgyro" --out "$tmp/x.csv"
expect_fail "record: a device with no gyro channels" 2 "no gyro channels" record "iio:adxl345?sysfs=$tmp/sys" --out "$tmp/x.csv"
expect_fail "record: wrong baud string" 2 "baud=fast: not a positive integer" record "serial:/dev/ttyS0?baud=fast&proto=witmotion" --out "$tmp/x.csv"
expect_fail "record: unsupported baud" 2 "baud 1234 is not a termios rate" record "serial:/dev/ttyS0?baud=1234&proto=witmotion" --out "$tmp/x.csv"
expect_fail "record: unknown protocol" 2 "unknown protocol \"nmea\"" record "serial:/dev/ttyS0?proto=nmea" --out "$tmp/x.csv"
expect_fail "record: missing serial port" 2 "/dev/nonexistent-tty: No such file" record "serial:/dev/nonexistent-tty?proto=witmotion" --out "$tmp/x.csv"
expect_fail "record: bad --duration" 2 "--duration soon" record "$tmp/rep.csv" --out "$tmp/x.csv" --duration soon
expect_fail "record: no --out" 2 "--out is required" record "$tmp/rep.csv"
printf '1\n2\n3\n' > "$tmp/nofs.csv"
expect_fail "live: a file without a rate" 2 "needs a rate: --rate, an Fs preamble" live "$tmp/nofs.csv"
finish
