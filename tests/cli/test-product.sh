#!/bin/bash
# The gyrf tool as a product: demo, paper, plots, several axes, time stamps,
# help/version/man page, and the bad-input paths of every subcommand. TAP.
# usage: test-product.sh GYRF SOURCE_ROOT PYTHON MANPAGE plots|no-plots
# (the last: whether the tool was built with PLplot; a plotting tool that
# cannot plot fails, one built without says so with TAP skips)
set -u
gyrf=$(readlink -f "$1"); root=$2; python=$3; manpage=$4; built_with=${5:-plots}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/tap.sh"
png() { "$python" "$(dirname "$0")/check_png.py" "$@"; }
data="$root/data/mpu6050-imucal-7min.csv.gz"
plots=0; "$gyrf" allan "$data" --column gx --scale 1/131 --plot "$tmp/probe.png" >/dev/null 2>"$tmp/err" && plots=1
if [ "$built_with" = plots ]; then
    [ "$plots" = 1 ] && ok "the tool plots (built with PLplot)" || not_ok "built with PLplot, but --plot fails" "$(cat "$tmp/err")"
else
    if [ "$plots" = 0 ] && grep -q "PLplot" "$tmp/err"; then
        echo "ok $((n + 1)) # SKIP PNG, SVG and PDF checks: the tool was built without PLplot"; n=$((n + 1))
    else not_ok "built without PLplot: --plot must fail naming PLplot" "$(cat "$tmp/err")"; fi
fi

# demo: the report, its JSON, and the three plots.
if (cd "$tmp" && "$gyrf" demo --quiet > demo.txt 2> demo.err); then
    if grep -q "1. Drift model" "$tmp/demo.txt" && grep -q "angle random walk N" "$tmp/demo.txt" &&
       grep -qE "^   (kf|ukf|pf|rpf|opf) " "$tmp/demo.txt"; then ok "demo: report with model, filters, Allan terms"
    else not_ok "demo: report" "$(cat "$tmp/demo.txt")"; fi
else not_ok "demo runs" "$(cat "$tmp/demo.err")"; fi
if [ "$plots" = 1 ]; then
    for f in identify filter allan; do
        if out=$(png "$tmp/gyrf-demo/$f.png" 1000 350); then ok "demo: $f.png is a valid, non-blank image"; echo "$out"
        else not_ok "demo: $f.png" "$out"; fi
    done
fi
"$gyrf" demo --json --no-plots --quiet > "$tmp/demo.json"
if "$python" - "$tmp/demo.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert d["n"] == 44930 and d["rate_hz"] == 100.0 and d["column"] == "gx"
assert set(d["filters"]) == {"kf", "ukf", "pf", "rpf", "opf"}
# ARW of the x gyro: 0.445 deg/sqrt(h) here; the data README's figure is near 0.45.
assert 0.40 < d["raw_allan"]["N"] < 0.50, d["raw_allan"]
# Every filter's output is smoother than the raw rate.
assert all(f["allan"]["N"] < d["raw_allan"]["N"] for f in d["filters"].values())
PY
then ok "demo --json: fields, ARW of the bundled recording, filters smooth"; else not_ok "demo --json"; fi

# paper: both tables, the paper's numbers labelled, JSON shape.
"$gyrf" paper --runs 4 --quiet > "$tmp/paper.txt"
if grep -q "Table 1" "$tmp/paper.txt" && grep -q "paper, rpf      1.03591    0.72980    0.35690" "$tmp/paper.txt" &&
   grep -q "Table 2" "$tmp/paper.txt" && grep -qE "^  rpf/200 " "$tmp/paper.txt"; then ok "paper: Tables 1 and 2 with the paper's values"
else not_ok "paper: tables" "$(cat "$tmp/paper.txt")"; fi
"$gyrf" paper --runs 4 --json > "$tmp/paper.json"
if "$python" - "$tmp/paper.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
t1 = d["table1"]["rmse"]
kf = t1["kf"]
# The exact KF bounds every filter (Monte Carlo noise aside); the UKF equals it.
assert abs(t1["ukf"] - kf) < 1e-9 * kf
for m in ("pf", "rpf", "opf"):
    assert set(t1[m]) == {"50", "100", "200"} and all(v > 0.98 * kf for v in t1[m].values())
assert d["table1"]["paper"]["rpf"]["200"] == 0.3569 and d["settings"]["runs"] == 4
rows = {r["series"]: r for r in d["table2"]["rows"]}
assert rows["raw"]["paper"]["Q"] == 0.92541 and rows["kf"]["paper"] is None and len(rows) == 12
PY
then ok "paper --json: tables, KF bound, paper values"; else not_ok "paper --json"; fi

# Plots of each subcommand, in each format.
if [ "$plots" = 1 ]; then
    "$gyrf" simulate --n 2000 --q 1 --r 0.5 > "$tmp/sim.csv"
    "$gyrf" identify "$tmp/sim.csv" --column measurement --rate 10 --plot "$tmp/id.png" >/dev/null &&
        out=$(png "$tmp/id.png" 1000 400) && ok "identify --plot: valid PNG" || not_ok "identify --plot" "$out"
    "$gyrf" filter "$tmp/sim.csv" --column measurement --rate 10 --method kf --ar 0.5235,-0.2411 --q 1 --r 0.5 \
        --plot "$tmp/f.svg" >/dev/null && grep -q "<svg" "$tmp/f.svg" && ok "filter --plot: SVG" || not_ok "filter --plot svg"
    "$gyrf" allan "$data" --column gx,gy,gz --scale 1/131 --units deg/s --plot "$tmp/a.pdf" >/dev/null &&
        head -c 5 "$tmp/a.pdf" | grep -q "%PDF" && ok "allan --plot: PDF, three axes" || not_ok "allan --plot pdf"
    expect_fail "--plot with an unknown extension" 2 "must end in .png, .svg or .pdf" allan "$data" --plot "$tmp/x.gif"
fi

# Several axes: labelled per axis, each the same as alone.
"$gyrf" allan "$data" --column gx,gy --scale 1/131 --json > "$tmp/multi.json"
"$gyrf" allan "$data" --column gy --scale 1/131 --json > "$tmp/gy.json"
if "$python" - "$tmp/multi.json" "$tmp/gy.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); g = json.load(open(sys.argv[2]))
assert [a["column"] for a in m["axes"]] == ["gx", "gy"]
assert m["axes"][1]["dev"] == g["dev"] and m["axes"][1]["noise"] == g["noise"]
PY
then ok "allan --column gx,gy: per-axis objects equal single runs"; else not_ok "allan multi-axis"; fi
"$gyrf" filter "$data" --column gx,gy --scale 1/131 --method kf --quiet > "$tmp/f2.csv"
if head -1 "$tmp/f2.csv" | grep -qx "t,gx_measurement,gx_estimate,gx_std,gy_measurement,gy_estimate,gy_std" &&
   [ "$(wc -l < "$tmp/f2.csv")" -eq 44931 ]; then ok "filter --column gx,gy: per-axis CSV columns"; else not_ok "filter multi-axis CSV"; fi
"$gyrf" identify "$data" --column gx,gz --scale 1/131 > "$tmp/id2.txt"
if grep -q "== axis gx ==" "$tmp/id2.txt" && grep -q "== axis gz ==" "$tmp/id2.txt"; then ok "identify: text per axis"; else not_ok "identify per axis"; fi

# Time stamps: rate from the stamps, gaps found and bridged.
"$python" - "$tmp" <<'PY'
import sys, random
random.seed(1)
with open(sys.argv[1] + "/stamped.csv", "w") as f:
    f.write("time,rate\n")
    k = 0
    for i in range(3000):
        if i == 1000: k += 25          # 25 samples lost
        if i == 2000: k += 3
        f.write(f"{k / 50.0:.4f},{random.gauss(0, 1):.6f}\n")
        k += 1
PY
"$gyrf" filter "$tmp/stamped.csv" --time-column time --column rate --method kf --ar 0.5 --q 1 --r 1 --json --quiet \
    > "$tmp/st.json" 2> "$tmp/st.err"
if grep -q "2 gaps in time, 28 samples missing (largest 25 before line 1002)" "$tmp/st.err" &&
   "$python" -c "import json,sys; d=json.load(open(sys.argv[1])); assert abs(d['rate_hz']-50)<1e-6 and d['gaps']==2 and d['missing_samples']==28 and d['axes'][0]['t'][1000]==20.5" "$tmp/st.json"
then ok "--time-column: rate 50 Hz derived, 2 gaps (28 samples) reported"; else not_ok "--time-column" "$(cat "$tmp/st.err")"; fi
printf 't,x\n0,1\n0.1,2\n0.05,3\n0.3,4\n' > "$tmp/back.csv"
expect_fail "time stamps that go back" 2 "back.csv:4: t: time stamps go back" allan "$tmp/back.csv" --time-column t --column x

# help, version, man page.
"$gyrf" --help > "$tmp/h.txt" && grep -q "demo" "$tmp/h.txt" && grep -q "paper" "$tmp/h.txt" && ok "--help lists the subcommands" || not_ok "--help"
"$gyrf" --version | grep -qE "^gyrf [0-9]+\.[0-9]+\.[0-9]+$" && ok "--version" || not_ok "--version"
# The subcommands as `gyrf --help` lists them (the lines after "Subcommands:").
subcommands=$("$gyrf" --help | sed -n '/^Subcommands:/,$p' | sed -n 's/^  \([a-z][a-z-]*\) .*/\1/p')
[ "$(echo $subcommands | wc -w)" -ge 10 ] && ok "--help lists $(echo $subcommands | wc -w) subcommands" ||
    not_ok "--help subcommand list" "$subcommands"
for c in $subcommands; do
    grep -q "^## $c\b" "$manpage" && ok "$c: a section in the man page" || not_ok "$c: no '## $c' section in the man page"
    "$gyrf" "$c" --help > "$tmp/h.txt" 2>&1 && grep -q -- "--" "$tmp/h.txt" || { not_ok "$c --help"; continue; }
    # Every option of the subcommand appears in the man page.
    missing=""
    for opt in $(grep -oE -- "--[a-z][a-z-]+" "$tmp/h.txt" | sort -u); do
        [ "$opt" = "--help" ] && continue
        grep -q -- "${opt//-/\\\\-}\|$opt" "$manpage" || missing="$missing $opt"
    done
    [ -z "$missing" ] && ok "$c: --help, every option in the man page" || not_ok "$c: options missing from the man page:$missing"
done

# Bad input, every subcommand: missing file, bad column, non-numeric cell with
# file:line, empty input, conflicting options. Exit 2, one message, no output.
printf 'a,b\n1,2\n3,x\n' > "$tmp/bad.csv"
: > "$tmp/empty.csv"
for c in identify allan filter; do
    expect_fail "$c: missing file" 2 "nope.csv: cannot open" "$c" "$tmp/nope.csv" --rate 10
    expect_fail "$c: bad column" 2 "no column named \"c\" \(columns: a, b\)" "$c" "$tmp/bad.csv" --column c --rate 10
    expect_fail "$c: non-numeric cell names file:line" 2 "bad.csv:3: not a number: \"x\"" "$c" "$tmp/bad.csv" --column b --rate 10
    expect_fail "$c: empty input" 2 "empty.csv: no data rows" "$c" "$tmp/empty.csv" --rate 10
    expect_fail "$c: time column = data column" 2 "is also the time column" "$c" "$tmp/bad.csv" --column a --time-column a --rate 10
done
expect_fail "identify: conflicting --order and --max-order" 2 "excludes" identify "$data" --order 2 --max-order 4
expect_fail "allan: conflicting --json and --csv" 2 "excludes" allan "$data" --json --csv
expect_fail "filter: --ar without --q" 2 "--ar needs --q" filter "$data" --ar 0.5
expect_fail "demo: missing file" 2 "nope.csv: cannot open" demo "$tmp/nope.csv"
expect_fail "demo: bad column" 2 "no column named" demo "$data" --column gw
expect_fail "paper: --runs 0" 2 "runs" paper --runs 0
expect_fail "mc: bad --particles" 2 "--particles" mc --particles 10,x
expect_fail "simulate: bad --ar" 2 "--ar: not a number" simulate --ar 0.5,y
expect_fail "unknown subcommand" 2 "gyrf: " frobnicate
finish
