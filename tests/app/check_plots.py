#!/usr/bin/env python3
"""check_plots.py MTPSIM SCRATCH [TRACE]: `mtpsim run --plot` on experiments/quickstart.toml (and, given a
trace, `mtpsim predict --plot` on it), then checks every plot: a PNG and its series CSV, listed in
summary.json's files; each series equal to what it was drawn from (frames.csv, rows.csv, predict.csv),
recomputed here, and the invariants it shows (the spans add up to the latency, the CDF rises to 1); the
folder is still one mtpsim recognises (a second run replaces it). Exits 77 (ctest: skipped) with a
message when /usr/bin/python3 cannot import matplotlib."""
import csv
import json
import os
import shutil
import subprocess
import sys

failures = []
SPANS = ["tracking_ms", "staleness_ms", "app_ms", "wait_ms", "display_ms"]


def fail(msg):
    failures.append(msg)


def close(a, b, tol=1e-9):
    return abs(a - b) <= tol * max(1.0, abs(a), abs(b))


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def check_pngs(out, names):
    summary = json.load(open(os.path.join(out, "summary.json")))
    for n in names:
        for ext in (".png", ".csv"):
            if n + ext not in summary["files"]:
                fail(f"{n}{ext}: not in summary.json's files")
        with open(os.path.join(out, n + ".png"), "rb") as f:
            head = f.read(8)
        if head != b"\x89PNG\r\n\x1a\n" or os.path.getsize(os.path.join(out, n + ".png")) < 2000:
            fail(f"{n}.png: not a PNG of a drawn plot")


def check_run(out):
    frames, lines = rows(os.path.join(out, "frames.csv")), rows(os.path.join(out, "rows.csv"))
    if not frames:
        fail("frames.csv is empty: nothing to compare")
        return
    check_pngs(out, ["error_over_time", "error_cdf", "error_per_line", "latency_spans", "frame_timeline"])
    s = rows(os.path.join(out, "error_over_time.csv"))
    if len(s) != len(frames):
        fail(f"error_over_time: {len(s)} points for {len(frames)} refreshes")
    for p, f in zip(s, frames):
        if (p["refresh"] != f["refresh"] or not close(float(p["photon_time_s"]), int(f["photon_time_ns"]) / 1e9)
                or not close(float(p["error_px"]), float(f["error_px"]))
                or not close(float(p["error_px_max"]), float(f["error_px_max"]))):
            fail(f"error_over_time: refresh {f['refresh']}: {p} is not frames.csv's")
            break
    cdf = rows(os.path.join(out, "error_cdf.csv"))
    errors = sorted(float(f["error_px"]) for f in frames)
    if [float(c["error_px"]) for c in cdf] != errors:
        fail("error_cdf: its errors are not frames.csv's, sorted")
    fractions = [float(c["fraction_at_or_below"]) for c in cdf]
    if any(b < a for a, b in zip(fractions, fractions[1:])) or not close(fractions[-1], 1.0):
        fail("error_cdf: the fractions do not rise to 1")
    per_line = rows(os.path.join(out, "error_per_line.csv"))
    if len(per_line) != len(lines):
        fail(f"error_per_line: {len(per_line)} lines for rows.csv's {len(lines)}")
    for p, r in zip(per_line, lines):
        if (p["line"] != r["line"] or not close(float(p["error_px_mean"]), float(r["error_px_mean"]))
                or not close(float(p["error_px_p95"]), float(r["error_px_p95"]))):
            fail(f"error_per_line: line {r['line']}: {p} is not rows.csv's")
    stacked = rows(os.path.join(out, "latency_spans.csv"))
    if not 0 < len(stacked) <= len(frames):
        fail(f"latency_spans: {len(stacked)} refreshes")
    by_refresh = {f["refresh"]: f for f in frames}
    for p in stacked:
        f = by_refresh.get(p["refresh"])
        if f is None or any(not close(float(p[s]), float(f[s])) for s in SPANS):
            fail(f"latency_spans: refresh {p['refresh']}: not frames.csv's spans")
        elif not close(sum(float(p[s]) for s in SPANS), float(f["latency_ms"]), 1e-6):
            fail(f"latency_spans: refresh {p['refresh']}: the spans do not add up to latency_ms")
    segments = rows(os.path.join(out, "frame_timeline.csv"))
    shown = sorted({int(s["refresh"]) for s in segments})
    if not shown:
        fail("frame_timeline: no frames")
    for n in shown:
        f = by_refresh[str(n)]
        seg = [s for s in segments if int(s["refresh"]) == n]
        if [s["span"] for s in seg] != [s[:-3] for s in SPANS]:
            fail(f"frame_timeline: refresh {n}: spans {[s['span'] for s in seg]}")
            continue
        if not close(float(seg[0]["start_ms"]), int(f["sensor_time_ns"]) / 1e6, 1e-12):
            fail(f"frame_timeline: refresh {n} does not start at its sensor time")
        if abs(float(seg[-1]["end_ms"]) - int(f["photon_time_ns"]) / 1e6) > 1e-6:
            fail(f"frame_timeline: refresh {n} does not end at its photon time")
        if any(not close(float(a["end_ms"]), float(b["start_ms"]), 1e-12) for a, b in zip(seg, seg[1:])):
            fail(f"frame_timeline: refresh {n}: its spans are not end to end")


def check_predict(out):
    check_pngs(out, ["predict_relative"])
    predict = rows(os.path.join(out, "predict.csv"))
    base = {(r["timing"], r["horizon_ms"]): float(r["rms_deg"]) for r in predict
            if r["predictor"] == "constant_velocity:rate=reports"}
    rel = rows(os.path.join(out, "predict_relative.csv"))
    if len(rel) != len(predict) or not base:
        fail(f"predict_relative: {len(rel)} rows for predict.csv's {len(predict)}")
    for p, r in zip(rel, predict):
        want = 100.0 * (float(r["rms_deg"]) / base[(r["timing"], r["horizon_ms"])] - 1.0)
        if p["predictor"] != r["predictor"] or not close(float(p["relative_pct"]), want, 1e-9):
            fail(f"predict_relative: {r['predictor']} {r['timing']} {r['horizon_ms']} ms: "
                 f"{p['relative_pct']} %, not {want} %")
        if r["predictor"] == "constant_velocity:rate=reports" and float(p["relative_pct"]) != 0.0:
            fail("predict_relative: constant velocity is not 0 % of itself")


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"{' '.join(cmd)}: exit {r.returncode}: {r.stderr.strip()}")
    return r


def main(argv):
    if len(argv) not in (3, 4):
        print(__doc__, file=sys.stderr)
        return 2
    if subprocess.run(["/usr/bin/python3", "-c", "import matplotlib"], capture_output=True).returncode != 0:
        print("skipped: /usr/bin/python3 cannot import matplotlib (apt-get install python3-matplotlib)")
        return 77
    mtpsim, scratch = argv[1], argv[2]
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    source = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    out = os.path.join(scratch, "quickstart")
    r = run([mtpsim, "run", os.path.join(source, "experiments", "quickstart.toml"), "-o", out, "--plot"])
    if "5 plots drawn with" not in r.stderr:
        fail(f"mtpsim run --plot did not say it drew 5 plots: {r.stderr.strip()}")
    check_run(out)
    # Drawn again by mtpsim plot, then replaced by a run: the folder stays mtpsim's throughout.
    run([mtpsim, "plot", out])
    check_run(out)
    run([mtpsim, "run", os.path.join(source, "experiments", "quickstart.toml"), "-q", "-o", out])
    if os.path.exists(os.path.join(out, "error_cdf.png")):
        fail("a later run left the earlier plots in place")
    if len(argv) == 4 and os.path.exists(argv[3]):
        pout = os.path.join(scratch, "predict")
        run([mtpsim, "predict", argv[3], "--format", "nasrabadi", "--horizons", "20,50", "--predictors",
             "none,constant_velocity:rate=reports,constant_acceleration", "-o", pout, "--plot"])
        check_predict(pout)
    elif len(argv) == 4:
        print(f"predict's plot not checked: {argv[3]} is absent")
    for msg in failures:
        print("FAIL:", msg)
    print("plots: " + ("ok" if not failures else f"{len(failures)} failures"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
