#!/bin/bash
# `gyrf simulate`, `gyrf filter`, `gyrf mc` through their command lines. TAP.
# usage: test-estimators.sh GYRF FIXTURE_DIR PYTHON
set -u
gyrf=$1; fixtures=$2; python=$3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/tap.sh"

"$gyrf" simulate --n 1000 --q 2 --r 0.5 --seed 4 > "$tmp/a.csv"
"$gyrf" simulate --n 1000 --q 2 --r 0.5 --seed 4 > "$tmp/b.csv"
"$gyrf" simulate --n 1000 --q 2 --r 0.5 --seed 5 > "$tmp/c.csv"
if head -n 1 "$tmp/a.csv" | grep -qx "t,truth,measurement" && [ "$(wc -l < "$tmp/a.csv")" -eq 1001 ] &&
   cmp -s "$tmp/a.csv" "$tmp/b.csv" && ! cmp -s "$tmp/a.csv" "$tmp/c.csv"; then ok "simulate: header, rows, seed"; else not_ok "simulate: header, rows, seed"; fi
# Sample statistics of the simulated AR(2): var(y - truth) ~ r, truth variance ~ gamma_0 (closed form).
if "$python" - "$tmp/a.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
z = [float(r["truth"]) for r in rows]; y = [float(r["measurement"]) for r in rows]
a1, a2, q, r = 0.5235, -0.2411, 2.0, 0.5
g0 = (1 - a2) * q / ((1 + a2) * ((1 - a2) ** 2 - a1 ** 2))
vz = sum(v * v for v in z) / len(z); vv = sum((b - a) ** 2 for a, b in zip(z, y)) / len(z)
sys.exit(0 if abs(vz / g0 - 1) < 0.15 and abs(vv / r - 1) < 0.15 else 1)
PY
then ok "simulate: variances match the model"; else not_ok "simulate: variances match the model"; fi

# filter --method kf with the true model equals statsmodels' Kalman filter (fixture) to 1e-10.
"$gyrf" filter "$fixtures/ar2_noise.csv" --column y --rate 10 --method kf --ar 0.5235,-0.2411 --q 1 --r 0.5 --detrend none > "$tmp/kf.csv"
if "$python" - "$tmp/kf.csv" "$fixtures/ar2_noise_kf.csv" <<'PY'
import csv, sys
ours = list(csv.DictReader(open(sys.argv[1]))); ref = list(csv.DictReader(open(sys.argv[2])))
assert len(ours) == len(ref) == 5000
worst = max(max(abs(float(o["estimate"]) - float(r["z_filtered"])), abs(float(o["std"]) - float(r["z_sd"]))) for o, r in zip(ours, ref))
sys.exit(0 if worst < 1e-10 else 1)
PY
then ok "filter kf equals the statsmodels Kalman filter"; else not_ok "filter kf equals the statsmodels Kalman filter" "$(head -3 "$tmp/kf.csv")"; fi
if head -n 1 "$tmp/kf.csv" | grep -qx "t,measurement,estimate,std"; then ok "filter: CSV header"; else not_ok "filter: CSV header"; fi
"$gyrf" filter "$fixtures/ar2_noise.csv" --column y --rate 10 --method rpf --particles 300 --seed 2 > "$tmp/rpf.csv" 2>"$tmp/err"
if grep -q "model by ML: AR(" "$tmp/err" && [ "$(wc -l < "$tmp/rpf.csv")" -eq 5001 ]; then ok "filter: model identified by ML by default"; else not_ok "filter: model identified by ML by default" "$(cat "$tmp/err")"; fi
# A bounded identification stretch: said on stderr, the filter still runs over every sample.
"$gyrf" filter "$fixtures/ar2_noise.csv" --column y --rate 10 --method kf --identify-samples 2000 > "$tmp/kf2.csv" 2>"$tmp/err"
if grep -q "exact ML on the first 2000 of 5000 samples" "$tmp/err" && [ "$(wc -l < "$tmp/kf2.csv")" -eq 5001 ]; then ok "filter: --identify-samples bounds the identification"; else not_ok "filter: --identify-samples bounds the identification" "$(cat "$tmp/err")"; fi

# A peaked likelihood (the issue seen on ADIS16405 run 1 x: AR(3), var(w) 0.119, var(v) 3.7e-5):
# the particle filters' std is never 0, stays near the KF's, and the counters are printed.
"$gyrf" simulate --ar 0.17,-0.03,0.007 --q 0.119 --r 3.7e-5 --n 20000 --seed 3 > "$tmp/peak.csv"
for m in kf pf rpf; do
    "$gyrf" filter "$tmp/peak.csv" --column measurement --rate 100 --method $m --ar 0.17,-0.03,0.007 --q 0.119 --r 3.7e-5 \
        --detrend none --json > "$tmp/peak_$m.json" 2>"$tmp/peak_$m.err"
done
if "$python" - "$tmp/peak_kf.json" "$tmp/peak_pf.json" "$tmp/peak_rpf.json" <<'PY'
import json, sys
kf, pf, rpf = (json.load(open(p))["axes"][0] for p in sys.argv[1:])
mean = lambda v: sum(v) / len(v)
for f in (pf, rpf):
    assert min(f["std"]) > 0, "a std of 0"
    assert abs(mean(f["std"]) / mean(kf["std"]) - 1) <= 0.2, (mean(f["std"]), mean(kf["std"]))
    assert f["collapsed_steps"] == 0 and f["guarded_steps"] == 20000
assert kf["collapsed_steps"] is None
PY
then ok "filter: peaked likelihood, PF/RPF std never 0 and near the KF's, counters in the JSON"; else not_ok "filter: peaked likelihood, PF/RPF std never 0 and near the KF's, counters in the JSON"; fi
if grep -q "rpf: no collapse in 20000 steps; 20000 steps drawn from the locally optimal proposal" "$tmp/peak_rpf.err" &&
   ! grep -q "collapse" "$tmp/peak_kf.err"; then ok "filter: counters printed for particle methods"; else not_ok "filter: counters printed for particle methods" "$(cat "$tmp/peak_rpf.err")"; fi
"$gyrf" filter "$tmp/peak.csv" --column measurement --rate 100 --method pf --ar 0.17,-0.03,0.007 --q 0.119 --r 3.7e-5 \
    --detrend none --particles 100 --no-collapse-guard > "$tmp/sir.csv" 2>"$tmp/sir.err"
if grep -q "warning: measurement: pf: the particle cloud collapsed at [1-9][0-9]* of 20000 steps" "$tmp/sir.err" &&
   awk -F, 'NR > 1 && $4 == 0 { bad = 1 } END { exit bad }' "$tmp/sir.csv"; then
    ok "filter --no-collapse-guard: collapse warned, std never 0"
else
    not_ok "filter --no-collapse-guard: collapse warned, std never 0" "$(cat "$tmp/sir.err")"
fi

"$gyrf" mc --runs 4 --n 500 --particles 30,60 --methods kf,ukf,pf,rpf,opf --json --quiet > "$tmp/mc.json"
if "$python" - "$tmp/mc.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
r = j["rmse"]; s = j["seconds"]
ok = set(r) == {"kf", "ukf", "pf", "rpf", "opf"} and set(r["pf"]) == {"30", "60"} and set(s["rpf"]) == {"30", "60"}
ok = ok and abs(r["kf"] - r["ukf"]) < 1e-9 * r["kf"] and all(r[m][k] >= 0.99 * r["kf"] for m in ("pf", "rpf", "opf") for k in ("30", "60"))
ok = ok and j["settings"]["runs"] == 4 and j["settings"]["n"] == 500
sys.exit(0 if ok else 1)
PY
then ok "mc: JSON shape, UKF = KF, no filter below the KF bound"; else not_ok "mc: JSON shape" "$(head -c 600 "$tmp/mc.json")"; fi
"$gyrf" mc --runs 3 --n 300 --particles 20 --methods pf --json --quiet > "$tmp/m1.json"
"$gyrf" mc --runs 3 --n 300 --particles 20 --methods pf --json --quiet > "$tmp/m2.json"
if "$python" -c "import json,sys; a=json.load(open(sys.argv[1])); b=json.load(open(sys.argv[2])); sys.exit(0 if a['rmse']==b['rmse'] else 1)" "$tmp/m1.json" "$tmp/m2.json"; then ok "mc: deterministic for a seed"; else not_ok "mc: deterministic for a seed"; fi

expect_fail "unknown method" 2 "method" filter "$fixtures/ar2_noise.csv" --rate 10 --method foo
expect_fail "mc: unknown method" 2 'unknown method "abc"' mc --runs 1 --n 10 --methods kf,abc
expect_fail "non-stationary model" 2 "stationary" mc --runs 1 --n 10 --ar 1.2,0.1
expect_fail "negative variance" 2 "q" filter "$fixtures/ar2_noise.csv" --rate 10 --ar 0.5 --q -1 --r 1
printf 'y\n1\n2\nnan\n' > "$tmp/nan.csv"
expect_fail "NaN sample names the line" 2 "nan.csv:4: not a finite number" filter "$tmp/nan.csv" --rate 10 --ar 0.5 --q 1 --r 1
expect_fail "missing file" 2 "cannot open" filter "$tmp/none.csv" --rate 10

finish
