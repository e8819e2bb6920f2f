# TAP helpers shared by the CLI test scripts (sourced). Needs $gyrf and $tmp.
n=0; failed=0
ok() { n=$((n + 1)); echo "ok $n - $1"; }
not_ok() { n=$((n + 1)); failed=$((failed + 1)); echo "not ok $n - $1"; shift; for l in "$@"; do echo "# $l"; done; }
# expect_fail DESC STATUS PATTERN ARGS...: exit status, a stderr message matching PATTERN, nothing on stdout.
expect_fail() {
    local desc=$1 want=$2 pattern=$3; shift 3
    "$gyrf" "$@" >"$tmp/out" 2>"$tmp/err" </dev/null
    local got=$?
    if [ "$got" -eq "$want" ] && grep -qE -- "$pattern" "$tmp/err" && [ ! -s "$tmp/out" ]; then
        ok "$desc"
    else
        not_ok "$desc" "exit $got (want $want)" "stderr: $(cat "$tmp/err")" "stdout: $(head -c 300 "$tmp/out")"
    fi
}
# finish: the TAP plan and the exit status.
finish() { echo "1..$n"; [ "$failed" -eq 0 ]; }
