#!/bin/sh
# The built libgyrf.so against the committed ABI baseline (abi/, an abidw dump
# of the last release and that release's libtool C:R:A).
#  - abidiff must find no incompatible change (removed or changed functions,
#    changed public types): any is a failure, with abidiff's report;
#  - functions added since the baseline must sit in a version node the
#    baseline does not have (a new node of src/libgyrf.map), and the C:R:A
#    numbers must have moved for them: current and age up by the same amount
#    (the SONAME major, current - age, unchanged);
#  - nothing else may differ (abidiff with additions filtered out reports 0).
# usage:
#   check-abi.sh check  LIB BASELINE_DIR CURRENT REVISION AGE HEADER_DIR...
#   check-abi.sh update LIB BASELINE_DIR CURRENT REVISION AGE HEADER_DIR...
# (update rewrites the baseline from LIB; see docs/abi.md.)
set -eu
mode=$1 lib=$2 base=$3 cur=$4 rev=$5 age=$6
shift 6
hdrs=""
for d in "$@"; do hdrs="$hdrs --headers-dir $d"; done
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# Only the exported interface and the types of the public headers; no source
# locations or build paths, so the dump is the same from any build folder.
# shellcheck disable=SC2086
abidw --exported-interfaces-only $hdrs --drop-private-types --no-corpus-path \
      --no-comp-dir-path --no-show-locs "$lib" > "$tmp/new.abi"

if [ "$mode" = update ]; then
    cp "$tmp/new.abi" "$base/libgyrf.so.0.abi"
    printf '%s:%s:%s\n' "$cur" "$rev" "$age" > "$base/libtool-version"
    echo "ABI baseline written: $base/libgyrf.so.0.abi (C:R:A $cur:$rev:$age)"
    exit 0
fi

if ! grep -q "elf-symbol name='gyrf_" "$tmp/new.abi"; then
    echo "FAIL: abidw found no gyrf_* function in $lib"; exit 1
fi
IFS=: read -r bcur brev bage < "$base/libtool-version"

rc=0
abidiff --suppressions "$base/suppressions.abignore" "$base/libgyrf.so.0.abi" "$tmp/new.abi" > "$tmp/report" || rc=$?
if [ $((rc & 3)) -ne 0 ]; then
    echo "FAIL: abidiff could not compare (exit $rc)"; cat "$tmp/report"; exit 1
fi
if [ $((rc & 8)) -ne 0 ]; then
    echo "FAIL: incompatible ABI change against the baseline (abidiff exit $rc):"
    cat "$tmp/report"; exit 1
fi

# name@version of every function symbol, baseline and new.
syms() { sed -n "s/.*<elf-symbol name='\([^']*\)' version='\([^']*\)'.*type='func-type'.*/\1 \2/p" "$1" | sort -u; }
syms "$base/libgyrf.so.0.abi" > "$tmp/old"
syms "$tmp/new.abi" > "$tmp/now"
cut -d' ' -f2 "$tmp/old" | sort -u > "$tmp/old-nodes"
cut -d' ' -f1 "$tmp/old" > "$tmp/old-names"
fail=0
# A symbol of the baseline must keep its version node.
while read -r name ver; do
    now=$(awk -v n="$name" '$1 == n { print $2 }' "$tmp/now")
    if [ -n "$now" ] && [ "$now" != "$ver" ]; then
        echo "FAIL: $name moved from version node $ver to $now"; fail=1
    fi
done < "$tmp/old"
added=$(awk 'NR == FNR { old[$1] = 1; next } !($1 in old)' "$tmp/old-names" "$tmp/now")
if [ -n "$added" ]; then
    echo "$added" | while read -r name ver; do
        if grep -qx "$ver" "$tmp/old-nodes"; then
            echo "FAIL: $name was added to version node $ver, which the baseline release already has; add a new node to the symbol map"
            echo 1 > "$tmp/bad"
        fi
    done
    [ -f "$tmp/bad" ] && fail=1
    if [ "$cur" -le "$bcur" ] || [ "$age" -le "$bage" ] || [ $((cur - age)) -ne $((bcur - bage)) ]; then
        echo "FAIL: functions were added but C:R:A is $cur:$rev:$age against the baseline's $bcur:$brev:$bage (an addition takes current+1, revision 0, age+1)"
        fail=1
    fi
fi
if [ $fail -ne 0 ]; then
    echo "abidiff's report:"; cat "$tmp/report"; exit 1
fi

rc=0
abidiff --no-added-syms --suppressions "$base/suppressions.abignore" "$base/libgyrf.so.0.abi" "$tmp/new.abi" > "$tmp/report2" || rc=$?
if [ $rc -ne 0 ]; then
    echo "FAIL: ABI changes besides added functions (abidiff exit $rc):"; cat "$tmp/report2"; exit 1
fi
n_added=0
[ -n "$added" ] && n_added=$(echo "$added" | wc -l)
echo "ok: $(wc -l < "$tmp/now") functions, $n_added added since the baseline (C:R:A $bcur:$brev:$bage -> $cur:$rev:$age), no incompatible change"
