#!/usr/bin/env python3
"""The report pages of gyrf imu --report and gyrf batch --report, opened in a
real browser: Debian's chromium, headless, driven by chromedriver through
python3-selenium, started here.

Usage: test-report-browser.py GYRF SOURCE_ROOT. TAP on stdout. Skips (a TAP skip plan)
with a message when chromium, chromedriver or selenium is missing.

Checked, on the sunsided MPU6050 six-axis recording (gyrf imu) and on a lot of
synthetic units with outliers, real driver bags and a failed unit, judged
against limits (gyrf batch):
- the page loads from a file:// URL with no console message of level
  warning or above and no network request but the page itself;
- every number the page shows with a JSON field (data-json) equals that
  field of the same run's JSON output: the exact value in data-value, the
  text to the digits it shows; every number cell of the tables has one;
- clicking a column's header sorts the units table by it (both ways), and
  clicking a unit's name opens its section with its plot;
- a screenshot is not blank. Screenshots go to $GYRF_REPORT_SHOTS when set
  (else a temporary folder).
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

GYRF, ROOT = sys.argv[1], sys.argv[2]
count = failed = 0


def check(ok, what):
    global count, failed
    count += 1
    failed += not ok
    print(("ok" if ok else "not ok") + f" {count} - " + " | ".join(str(what).splitlines()))


def skip(why):
    print(f"1..0 # SKIP {why}")
    sys.exit(0)


try:
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.by import By
except ImportError:
    skip("python3-selenium not installed (apt-get install -y chromium chromium-driver python3-selenium)")
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver") or ("/usr/bin/chromedriver" if os.path.exists("/usr/bin/chromedriver") else None)
if not CHROMIUM or not DRIVER:
    skip("no chromium / chromedriver (apt-get install -y chromium chromium-driver)")

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
try:
    import numpy  # noqa: F401 (lot_generator needs it)
    import lot_generator as lot
except ImportError as e:
    skip(f"{e.name} not installed (apt-get install python3-numpy)")


def not_blank(path, min_w, min_h):
    """check_png.py's verdict (a valid PNG of that size, not blank) and its line."""
    r = subprocess.run([sys.executable, os.path.join(os.path.dirname(os.path.abspath(__file__)), "check_png.py"), path,
                        str(min_w), str(min_h)], capture_output=True, text=True)
    return r.returncode == 0, r.stdout.strip().lstrip("# ")


def field(doc, path):
    for part in path.split("."):
        doc = doc[int(part)] if isinstance(doc, list) else doc[part]
    return doc


def shown_matches(text, value):
    """The shown text is the value to the digits it shows ("< " and "+-" parts aside)."""
    t = text.replace("<", "").strip()
    try:
        x = float(t)
    except ValueError:
        return False
    mant = t.lower().split("e")[0].lstrip("-").replace(".", "").lstrip("0") or "0"
    digits = max(1, len(mant))
    if value == 0:
        return x == 0
    ulp = 10 ** (math.floor(math.log10(abs(value))) - digits + 1)
    return abs(x - value) <= 0.5 * ulp * (1 + 1e-9)


def numbers_match(d, doc, what):
    cells = d.execute_script(
        "return Array.from(document.querySelectorAll('[data-json]')).map(e => "
        "[e.getAttribute('data-json'), e.getAttribute('data-value'), e.textContent]);")
    bad = []
    for path, exact, text in cells:
        try:
            v = field(doc, path)
        except (KeyError, IndexError, ValueError) as e:
            bad.append(f"{path}: not in the JSON ({e})")
            continue
        if exact is None:  # text only (warnings)
            if text.strip() != str(v):
                bad.append(f"{path}: {text!r} != {v!r}")
            continue
        if v is None:
            if exact != "null":
                bad.append(f"{path}: {exact} shown, JSON null")
            continue
        if exact == "null" or float(exact) != float(v) or not shown_matches(text, float(v)):
            bad.append(f"{path}: shown {text!r} (exact {exact}), JSON {v!r}")
    check(cells and not bad, f"{what}: {len(cells)} numbers equal their JSON fields {bad[:5]}")
    # Every number cell of the tables names its field (a failed unit's '-' aside).
    loose = d.execute_script(
        "return Array.from(document.querySelectorAll('table td.num')).filter(e => "
        "!e.hasAttribute('data-json') && e.getAttribute('data-value') !== 'null' && "
        "!e.closest('table.meta')).length;")
    check(loose == 0, f"{what}: every number cell of the tables carries its JSON field ({loose} without)")


def start_browser():
    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for a in ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1280,1800",
              "--disable-background-networking", "--no-first-run"]:
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    return webdriver.Chrome(service=Service(DRIVER), options=opts)


def load(d, path, what, shots):
    url = "file://" + os.path.abspath(path)
    d.get_log("performance")  # drop what came before
    d.get(url)
    time.sleep(0.3)
    logs = [e for e in d.get_log("browser") if e.get("level") in ("WARNING", "SEVERE")]
    check(not logs, f"{what}: no console warnings or errors {[e.get('message') for e in logs][:3]}")
    requests = []
    for e in d.get_log("performance"):
        m = json.loads(e["message"])["message"]
        if m.get("method") == "Network.requestWillBeSent":
            requests.append(m["params"]["request"]["url"])
    others = [u for u in requests if u != url and not u.startswith("data:")]
    check(not others, f"{what}: no network request besides the page ({len(requests)} requests, others: {others[:3]})")
    shot = os.path.join(shots, os.path.basename(path).replace(".html", ".png"))
    with open(shot, "wb") as f:
        f.write(d.get_screenshot_as_png())
    ok, line = not_blank(shot, 1000, 1000)
    check(ok, f"{what}: the screenshot is not blank ({line})")


def column_values(d, table, col):
    return d.execute_script(
        "return Array.from(document.querySelectorAll('#" + table + " tbody tr')).map(r => {"
        "var c = r.cells[" + str(col) + "]; var v = c.getAttribute('data-sort');"
        "if (v === null) v = c.getAttribute('data-value'); return v === null ? c.textContent : v; });")


def sorted_like(values, reverse):
    nums = [float(v) for v in values if v not in (None, "null", "")]
    nulls_at_end = all(v in (None, "null", "") for v in values[len(nums):]) if not reverse else \
        all(v in (None, "null", "") for v in values[:len(values) - len(nums)])
    return nums == sorted(nums, reverse=reverse) and nulls_at_end


tmp = tempfile.mkdtemp(prefix="gyrf-report-")
shots = os.environ.get("GYRF_REPORT_SHOTS") or tmp
os.makedirs(shots, exist_ok=True)
d = None
try:
    # The IMU page: the six-axis sunsided file, and its JSON from the same run.
    six = os.path.join(ROOT, "tests", "reference", "recordings", "mpu6050_unmoved_x_forward_10min.csv.gz")
    args = [GYRF, "imu", six, "--time-column", "t_s", "--column", "gx_dps,gy_dps,gz_dps", "--units", "deg/s",
            "--accel-column", "ax_g,ay_g,az_g", "--out", os.path.join(tmp, "imu"), "--quiet",
            "--report", os.path.join(tmp, "imu_report.html")]
    r = subprocess.run(args + ["--json"], capture_output=True, text=True)
    check(r.returncode == 0, f"gyrf imu --report exit 0 ({r.stderr.strip()[-200:]})")
    imu_json = json.loads(r.stdout)

    # The lot: 24 synthetic units (two outliers), two real driver bags, an
    # empty file; limits that fail one unit.
    lot_dir = os.path.join(tmp, "lot")
    os.mkdir(lot_dir)
    for i in range(24):
        terms = [dict(lot.TRUTH) for _ in range(3)]
        if i == 5:
            terms[0]["N"] *= 3.0
        if i == 17:
            terms[2]["K"] *= 4.0
        lot.write_csv(os.path.join(lot_dir, "unit_%03d.csv" % i), lot.unit(3000 + i, terms))
    for b in ("drivers/usb_250hz.bag", "imu_tools/sparkfun_razor.bag"):
        shutil.copy(os.path.join(ROOT, "tests", "fixtures", "bags", b), lot_dir)
    open(os.path.join(lot_dir, "unit_empty.csv"), "w").close()
    # A name full of markup: shown as written, never parsed as HTML.
    odd = "unit_<i>&amp;'\"<script>x"  # (no '/': a file name)
    lot.write_csv(os.path.join(lot_dir, odd + ".csv"), lot.unit(4000, [dict(lot.TRUTH) for _ in range(3)]))
    limits = os.path.join(tmp, "limits.yaml")
    with open(limits, "w") as f:
        f.write("gyroscope:\n  noise_density: 2.0e-3\n  random_walk: {max: 1.0e-2}\n")
    table = os.path.join(tmp, "lot.json")
    r = subprocess.run([GYRF, "batch", lot_dir, "--out", table, "--limits", limits, "--units", "rad/s", "--column",
                        "gx,gy,gz", "--jobs", "2", "--quiet", "--plot", "none",
                        "--report", os.path.join(tmp, "lot_report.html")], capture_output=True, text=True)
    check(r.returncode == 1, f"gyrf batch --report: exit 1 (one failed unit) ({r.stderr.strip()[-200:]})")
    check(any(row["unit"] == odd for row in json.load(open(table))["rows"]) if r.returncode == 1 else False,
          "the unit named with markup is in the table")
    lot_json = json.load(open(table))

    d = start_browser()
    load(d, os.path.join(tmp, "imu_report.html"), "IMU page", shots)
    numbers_match(d, imu_json, "IMU page")
    n_plots = d.execute_script("return document.querySelectorAll('figure svg').length;")
    check(n_plots == 2, f"IMU page: one plot per sensor ({n_plots})")
    files = d.execute_script("return Array.from(document.querySelectorAll('pre')).map(p => p.id);")
    check(len(files) >= 7 and "file-kalibr" in files, f"IMU page: every parameter file ready to copy ({files})")
    kalibr = d.find_element(By.ID, "file-kalibr").text
    with open(os.path.join(tmp, "imu", "imu.yaml")) as f:
        check(kalibr.strip() == f.read().strip(), "IMU page: the Kalibr file shown is the one written")

    load(d, os.path.join(tmp, "lot_report.html"), "lot page", shots)
    numbers_match(d, lot_json, "lot page")
    names_shown = d.execute_script("return Array.from(document.querySelectorAll('#units a.open-unit'))"
                                   ".map(a => a.textContent);")
    planted = d.execute_script("return document.querySelectorAll('#units i, body script').length;")
    check(odd in names_shown and planted == 1, f"lot page: a unit's name with markup shown as written, no element made "
                                               f"of it ({planted} script/i elements: the page's own script alone)")
    first = d.execute_script("return Array.from(document.querySelectorAll('#units tbody tr'))"
                             ".slice(0, 6).map(r => r.classList.contains('outlier'));")
    flagged = sum(1 for row in lot_json["rows"] if row["outlier"] is True)
    check(flagged >= 2 and all(first[:min(flagged, 6)]), f"lot page: outliers first ({flagged} outlier rows)")

    headers = d.find_elements(By.CSS_SELECTOR, "#units thead th")
    names = [h.text.strip() for h in headers]
    nd = next(i for i, n in enumerate(names) if n.startswith("noise density"))
    headers[nd].click()
    up = column_values(d, "units", nd)
    headers[nd].click()
    down = column_values(d, "units", nd)
    check(sorted_like(up, False) and sorted_like(down, True) and len(up) == len(lot_json["rows"]),
          f"lot page: a click on 'noise density N' sorts ascending, a second descending ({len(up)} rows)")
    headers[0].click()
    units_col = column_values(d, "units", 0)
    check(units_col == sorted(units_col), "lot page: a click on 'unit' sorts by name")

    # Open an outlier unit by clicking its name.
    outlier_unit = next(row["unit"] for row in lot_json["rows"] if row["outlier"] is True)
    link = next(a for a in d.find_elements(By.CSS_SELECTOR, "#units a.open-unit") if a.text == outlier_unit)
    target = link.get_attribute("href").split("#")[1]
    was_open = d.execute_script(f"return document.getElementById('{target}').open;")
    link.click()
    time.sleep(0.2)
    section = d.find_element(By.ID, target)
    opened = d.execute_script(f"return document.getElementById('{target}').open;")
    svg = section.find_elements(By.CSS_SELECTOR, "svg")
    check(not was_open and opened and svg and svg[0].is_displayed() and outlier_unit in section.text,
          f"lot page: clicking {outlier_unit} opens its section with its plot ({target})")
    shot = os.path.join(shots, "lot_report_unit.png")
    with open(shot, "wb") as f:
        f.write(section.screenshot_as_png)
    ok, line = not_blank(shot, 400, 200)
    check(ok, f"lot page: the opened unit's section is not blank ({line})")
finally:
    if d is not None:
        d.quit()
    if not os.environ.get("GYRF_REPORT_SHOTS"):
        shutil.rmtree(tmp, ignore_errors=True)
print(f"1..{count}")
sys.exit(1 if failed else 0)
