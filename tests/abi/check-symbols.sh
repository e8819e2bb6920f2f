#!/bin/sh
# The shared library's dynamic symbol table holds only gyrf_* functions, and
# exactly those the version script exports and the headers declare GYRF_API.
# usage: check-symbols.sh LIBGYRF.so MAPFILE HEADER...
set -eu
lib=$1; map=$2; shift 2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# Defined dynamic symbols, without the version-node marker (type A).
nm -D --defined-only "$lib" | awk '$2 != "A" { sub(/@.*/, "", $3); print $3 }' | sort -u > "$tmp/exported"
bad=$(grep -v '^gyrf_' "$tmp/exported" || true)
if [ -n "$bad" ]; then
    echo "FAIL: non-gyrf symbols exported:"; echo "$bad"; exit 1
fi
# Every exported symbol is a function (T), not data.
nm -D --defined-only "$lib" | awk '$2 != "A" && $2 != "T" { print "FAIL: not a function: " $0; f=1 } END { exit f }'

# Globals of the version script.
sed -n '/global:/,/local:/p' "$map" | grep -o 'gyrf_[a-z0-9_]*' | sort -u > "$tmp/map"
# Functions declared GYRF_API in the public headers.
cat "$@" | tr '\n' ' ' | grep -o 'GYRF_API[^;(]*(' | grep -o 'gyrf_[a-z0-9_]*[[:space:]]*($' | tr -d ' (' | sort -u > "$tmp/declared"

if ! diff -u "$tmp/map" "$tmp/exported"; then echo "FAIL: exports differ from the version script"; exit 1; fi
if ! diff -u "$tmp/declared" "$tmp/exported"; then echo "FAIL: exports differ from the GYRF_API declarations"; exit 1; fi
echo "ok: $(wc -l < "$tmp/exported") gyrf_* symbols, matching map and headers"
