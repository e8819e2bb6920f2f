#!/bin/bash
# Debian packages of libgyrf from a clean tree: the `meson dist` tarball of the
# committed HEAD plus packaging/debian/, built with dpkg-buildpackage, checked
# with lintian, installed, and tested with autopkgtest (null runner: on this
# machine, so run it as root on a machine you can install packages on).
#
# Usage: tools/build-debs.sh [--nocheck] [--twice] [OUTDIR]
#   OUTDIR     where the .deb, .changes and source package go (default build-deb/)
#   --nocheck  skip the test suite during the package build (DEB_BUILD_OPTIONS=nocheck)
#   --twice    build a second time with the same SOURCE_DATE_EPOCH and compare the
#              .deb checksums (reproducibility) before going on
#
# Needs: debhelper dh-python devscripts lintian autopkgtest fakeroot, and the
# Build-Depends of packaging/debian/control (apt-get build-dep cannot read them
# before the tree exists: they are installed from the control file below).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
nocheck=0
twice=0
out=""
for arg in "$@"; do
    case "$arg" in
    --nocheck) nocheck=1 ;;
    --twice) twice=1 ;;
    -*) echo "build-debs: unknown option $arg" >&2; exit 2 ;;
    *) out=$arg ;;
    esac
done
out=$(realpath -m "${out:-$root/build-deb}")
as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }
say() { echo "build-debs: $*" >&2; }
if [ -n "$(git -C "$root" status --porcelain --untracked-files=no)" ]; then
    say "warning: uncommitted changes are not in the dist tarball (it is made from HEAD)"
fi

# Build dependencies, read from the control file (build profiles stripped).
mapfile -t deps < <(sed -n '/^Build-Depends:/,/^[A-Z][a-zA-Z-]*:/p' "$root/packaging/debian/control" |
    sed '$d' | sed 's/^Build-Depends://' | tr ',' '\n' | sed 's/<[^>]*>//g; s/([^)]*)//g; s/|.*//' |
    tr -d ' ' | sed '/^$/d' | sed 's/^debhelper-compat$/debhelper/; s/^dh-sequence-python3$/dh-python/')
missing=()
for p in "${deps[@]}" devscripts lintian autopkgtest fakeroot; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
    say "installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    as_root apt-get update -qq
    as_root apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

work=$(mktemp -d /tmp/gyrf-debs.XXXXXX)
trap 'rm -rf "$work"' EXIT
version=$(sed -n "s/^  version: '\(.*\)',$/\1/p" "$root/meson.build")
debversion=$(dpkg-parsechangelog -l "$root/packaging/debian/changelog" -S Version)
[ "${debversion%-*}" = "$version" ] || { say "packaging/debian/changelog is at $debversion, meson.build at $version"; exit 1; }

# The dist tarball: the committed files alone (a configured build dir is all
# `meson dist` needs; its tests run in the package build instead).
start=$(date +%s)
meson setup "$work/dist" "$root" -Dtests=disabled -Dtool=disabled -Dpython=disabled -Doctave=disabled \
    -Dbench=disabled >/dev/null
meson dist -C "$work/dist" --no-tests --formats xztar >/dev/null
tarball="$work/dist/meson-dist/libgyrf-$version.tar.xz"

build_once() { # $1: folder to build in; leaves the results in $1
    local dir=$1
    mkdir -p "$dir"
    cp "$tarball" "$dir/libgyrf_$version.orig.tar.xz"
    tar -C "$dir" -xf "$tarball"
    cp -r "$root/packaging/debian" "$dir/libgyrf-$version/debian"
    local opts="${DEB_BUILD_OPTIONS:-}"
    [ $nocheck = 1 ] && opts="$opts nocheck"
    (cd "$dir/libgyrf-$version" && DEB_BUILD_OPTIONS="$opts" dpkg-buildpackage -us -uc >"$dir/build.log" 2>&1) || {
        tail -60 "$dir/build.log" >&2
        say "dpkg-buildpackage failed (log above)"
        exit 1
    }
}

build_once "$work/a"
say "built in $(($(date +%s) - start)) s"
if [ $twice = 1 ]; then
    build_once "$work/b"
    (cd "$work/a" && sha256sum ./*.deb) > "$work/a.sum"
    (cd "$work/b" && sha256sum ./*.deb) > "$work/b.sum"
    cat "$work/a.sum"
    if cmp -s "$work/a.sum" "$work/b.sum"; then
        say "reproducible: both builds gave bit-identical .deb files"
    else
        diff "$work/a.sum" "$work/b.sum" >&2 || true
        say "NOT reproducible"
        exit 1
    fi
fi

mkdir -p "$out"
rm -f "$out"/*.deb "$out"/*.changes "$out"/*.buildinfo "$out"/*.dsc "$out"/*.tar.* 2>/dev/null || true
cp "$work/a"/*.deb "$work/a"/*.changes "$work/a"/*.buildinfo "$work/a"/*.dsc "$work/a"/*.tar.* "$out"/
cp "$work/a/build.log" "$out/build.log"
changes=$(ls "$out"/*.changes)
say "packages in $out"

# lintian: no error and no warning (pedantic and info tags are printed).
lintian --pedantic --info --display-info --fail-on error,warning "$changes"
say "lintian: no error, no warning"

# Installed one at a time (libgyrf0 alone must pull no -dev package), removed
# leaving nothing behind, then all together for the autopkgtest.
export DEBIAN_FRONTEND=noninteractive
pkgs=(libgyrf0 libgyrf-dev gyrf python3-gyrf)
for p in "${pkgs[@]}"; do
    debs=("$out/${p}_"*.deb)
    [ "$p" = libgyrf0 ] || debs+=("$out/libgyrf0_"*.deb) # its one dependency from this set
    as_root apt-get install -y -qq --no-install-recommends "${debs[@]}" >/dev/null
    installed=$({ dpkg-query -W -f '${db:Status-Abbrev} ${Package}\n' "${pkgs[@]}" 2>/dev/null || true; } | awk '/^ii/ {print $2}' | sort | tr '\n' ' ')
    expected=$(printf '%s\n' "$p" libgyrf0 | sort -u | tr '\n' ' ')
    if [ "$installed" != "$expected" ]; then say "installing $p gave: $installed"; exit 1; fi
    files=$(dpkg -L "$p" | grep -v '^/\.$')
    as_root dpkg --purge "${pkgs[@]}" >/dev/null 2>&1
    for f in $files; do
        if [ -f "$f" ] || [ -L "$f" ]; then say "$p: $f left behind after purge"; exit 1; fi
    done
done
say "each package installs alone and purges leaving no file"

autopkgtest "$out"/*.deb "$work/a/libgyrf-$version" -- null
as_root dpkg --purge "${pkgs[@]}" >/dev/null 2>&1 # leave the machine as it was
say "autopkgtest passed; $(($(date +%s) - start)) s in all"
