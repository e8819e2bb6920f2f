#!/bin/sh
# Installs the build into a temporary DESTDIR, then builds and runs a tiny C
# consumer with nothing but `pkg-config --cflags --libs gyrf` from that tree.
# Also: the installed .pc has no Requires (Eigen stays private; the bag
# readers' zlib, sqlite3, zstd, lz4 and bz2 are Requires.private/Libs.private,
# what a static link of libgyrf.a needs), no installed
# header mentions Eigen, and the installed library's SONAME is libgyrf.so.0.
# The C example of the README is compiled and run the same way, and so is
# tests/abi/imu_from_bag.c (below).
# usage: check-install.sh BUILD_DIR CC CONSUMER.c README.md [IMU_PROGRAM.c BAG_DIR GYRF TEXT_PROGRAM.c SOURCE_ROOT]
set -eu
build=$1; cc=$2; consumer=$3; readme=$4
imu_program=${5:-}; bag_dir=${6:-}; gyrf=${7:-}; text_program=${8:-}; root=${9:-}
dest=$(mktemp -d); trap 'rm -rf "$dest"' EXIT
meson install -C "$build" --destdir "$dest" --no-rebuild --quiet >/dev/null
pc=$(find "$dest" -name gyrf.pc | head -n 1)
[ -n "$pc" ] || { echo "FAIL: gyrf.pc not installed"; exit 1; }
if grep -Ei '^Requires:|eigen' "$pc"; then echo "FAIL: gyrf.pc leaks a dependency"; exit 1; fi
incdir=$(find "$dest" -type d -path '*/include/gyrf' | head -n 1)
if grep -rlE 'Eigen/|Eigen::|eigen3' "$incdir"; then echo "FAIL: an installed header mentions Eigen"; exit 1; fi
so=$(find "$dest" -name 'libgyrf.so.0' | head -n 1)
[ -n "$so" ] || { echo "FAIL: libgyrf.so.0 not installed"; exit 1; }
soname=$(objdump -p "$so" | awk '/SONAME/ { print $2 }')
[ "$soname" = "libgyrf.so.0" ] || { echo "FAIL: SONAME is '$soname'"; exit 1; }

export PKG_CONFIG_PATH="$(dirname "$pc")"
export PKG_CONFIG_SYSROOT_DIR="$dest"
flags=$(pkg-config --cflags --libs gyrf)
echo "pkg-config: $flags"
# shellcheck disable=SC2086
$cc -std=c99 -pedantic -Werror -Wall -Wextra -o "$dest/consumer" "$consumer" $flags -lm
LD_LIBRARY_PATH="$(dirname "$so")" "$dest/consumer"

# The README's C example, with a main that feeds it an AR(1) series.
awk '/^```c$/ { f = 1; next } /^```$/ { f = 0 } f' "$readme" > "$dest/readme.c"
[ "$(wc -l < "$dest/readme.c")" -le 10 ] || { echo "FAIL: README C example is longer than 10 lines"; exit 1; }
cat >> "$dest/readme.c" <<'EOC'
int main(void)
{
    static double x[3000];
    double z = 0.0;
    unsigned long s = 99u;
    for (int k = 0; k < 3000; ++k) {
        s = s * 1103515245u + 12345u;
        z = 0.6 * z + ((double)((s >> 8) % 10000u) / 10000.0 - 0.5);
        x[k] = z;
    }
    return print_drift_model(x, 3000, 100.0);
}
EOC
# shellcheck disable=SC2086
$cc -std=c99 -pedantic -Werror -Wall -Wextra -o "$dest/readme" "$dest/readme.c" $flags
LD_LIBRARY_PATH="$(dirname "$so")" "$dest/readme" | grep -E '^AR\(1\): a1 = 0\.(5[5-9]|6[0-5])' || { echo "FAIL: README example output"; exit 1; }

# A C program on the installed headers alone writes Kalibr's imu.yaml from
# real driver bags (tests/fixtures/bags/imu_tools) through gyrf_imu: the
# bytes must be those `gyrf imu --format kalibr` writes.
if [ -n "${imu_program:-}" ] && [ -x "${gyrf:-}" ]; then
    # shellcheck disable=SC2086
    $cc -std=c99 -pedantic -Werror -Wall -Wextra -o "$dest/imu_from_bag" "$imu_program" $flags
    for bag in "$bag_dir"/ardrone_imu.bag "$bag_dir"/phidgets_imu_upside_down.bag; do
        mkdir -p "$dest/tool"
        LD_LIBRARY_PATH="$(dirname "$so")" "$dest/imu_from_bag" "$bag" "$dest/c.yaml"
        "$gyrf" imu "$bag" --format kalibr --out "$dest/tool" --quiet > /dev/null 2>&1 ||
            { echo "FAIL: gyrf imu $bag"; exit 1; }
        cmp "$dest/c.yaml" "$dest/tool/imu.yaml" || { echo "FAIL: imu.yaml of $bag differs"; diff "$dest/c.yaml" "$dest/tool/imu.yaml"; exit 1; }
        echo "imu.yaml of $(basename "$bag"): the C program's bytes are gyrf imu's ($(wc -c < "$dest/c.yaml") bytes)"
    done
fi

# The same from text recordings through gyrf_recording (gyrf-recording.h):
# the bundled MPU6050 file (Fs preamble, counts scaled) and the sunsided one
# (a time column, deg/s and g).
if [ -n "${text_program:-}" ] && [ -x "${gyrf:-}" ]; then
    # shellcheck disable=SC2086
    $cc -std=c99 -pedantic -Werror -Wall -Wextra -o "$dest/imu_from_text" "$text_program" $flags
    check_text() { # FILE GYRO UNIT SCALE TIME ACCEL ACCEL_SCALE, then the tool's own options
        file=$1; shift
        rm -rf "$dest/tool"; mkdir -p "$dest/tool"
        LD_LIBRARY_PATH="$(dirname "$so")" "$dest/imu_from_text" "$file" "$1" "$2" "$3" "$4" "$5" "$6" "$dest/c.yaml"
        shift 6
        "$gyrf" imu "$file" "$@" --format kalibr --out "$dest/tool" --quiet > /dev/null 2>&1 ||
            { echo "FAIL: gyrf imu $file"; exit 1; }
        cmp "$dest/c.yaml" "$dest/tool/imu.yaml" || { echo "FAIL: imu.yaml of $file differs"; diff "$dest/c.yaml" "$dest/tool/imu.yaml"; exit 1; }
        echo "imu.yaml of $(basename "$file"): the C program's bytes are gyrf imu's ($(wc -c < "$dest/c.yaml") bytes)"
    }
    check_text "$root/data/mpu6050-imucal-7min.csv.gz" gx,gy,gz deg/s 0.007633587786259542 - ax,ay,az 0.0005985412597656250 \
        --column gx,gy,gz --scale 0.007633587786259542 --units deg/s --accel-column ax,ay,az --accel-scale 0.0005985412597656250
    check_text "$root/tests/reference/recordings/mpu6050_unmoved_x_forward_10min.csv.gz" gx_dps,gy_dps,gz_dps deg/s 1 t_s \
        ax_g,ay_g,az_g 9.80665 --time-column t_s --column gx_dps,gy_dps,gz_dps --units deg/s --accel-column ax_g,ay_g,az_g \
        --accel-scale 9.80665
fi
