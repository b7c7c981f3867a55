#!/usr/bin/env python3
"""plot_results.py RESULTS_DIR OUT_DIR: the plots of an mtpsim results folder, drawn with matplotlib, each
PNG with the series it plots as a CSV of the same name beside it (so a test can compare them with the
results). `mtpsim plot` (sim/app/plot_command.cpp) runs it into a staging folder and adds the files to the
results folder's manifest.

A run's folder (frames.csv, rows.csv): error_over_time, error_cdf, error_per_line, latency_spans,
frame_timeline. A predict folder (predict.csv): predict_relative (each predictor's RMS error relative to
constant velocity, per horizon and timing). Missing inputs (a CSV turned off) skip their plots, saying so
on stderr."""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SPANS = ["tracking_ms", "staleness_ms", "app_ms", "wait_ms", "display_ms"]
TIMELINE_FRAMES = 6  # frames on the timeline plot
STACKED_REFRESHES = 90  # refreshes on the stacked latency plot (1 s at 90 Hz)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def write_series(out_dir, name, header, rows):
    with open(os.path.join(out_dir, name + ".csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        w.writerows(rows)


def save(fig, out_dir, name, written):
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, name + ".png"), dpi=100, metadata={"Software": None})
    plt.close(fig)
    written += [name + ".png", name + ".csv"]


def error_over_time(frames, out_dir, title, written):
    rows = [(int(f["refresh"]), int(f["photon_time_ns"]) * 1e-9, float(f["error_px"]), float(f["error_px_max"]))
            for f in frames]
    write_series(out_dir, "error_over_time", ["refresh", "photon_time_s", "error_px", "error_px_max"], rows)
    fig, ax = plt.subplots(figsize=(9, 3.5))
    ax.plot([r[1] for r in rows], [r[2] for r in rows], lw=0.8, label="mean over the reference line")
    ax.plot([r[1] for r in rows], [r[3] for r in rows], lw=0.6, alpha=0.6, label="max over the reference line")
    ax.set_xlabel("photon time [s]")
    ax.set_ylabel("MTP error [px]")
    ax.set_title(title + ": error per refresh")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, out_dir, "error_over_time", written)


def error_cdf(frames, out_dir, title, written):
    errors = sorted(float(f["error_px"]) for f in frames)
    n = len(errors)
    rows = [(e, (i + 1) / n) for i, e in enumerate(errors)]
    write_series(out_dir, "error_cdf", ["error_px", "fraction_at_or_below"], rows)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.step([r[0] for r in rows], [r[1] for r in rows], where="post")
    ax.set_xlabel("MTP error [px]")
    ax.set_ylabel("fraction of refreshes at or below [-]")
    ax.set_ylim(0, 1)
    ax.set_title(title + ": error CDF")
    ax.grid(True, alpha=0.3)
    save(fig, out_dir, "error_cdf", written)


def error_per_line(lines, out_dir, title, written):
    rows = [(int(r["line"]), r["eye"], float(r["error_px_mean"]), float(r["error_px_p95"])) for r in lines]
    write_series(out_dir, "error_per_line", ["line", "eye", "error_px_mean", "error_px_p95"], rows)
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot([r[0] for r in rows], [r[2] for r in rows], marker=".", label="mean")
    ax.plot([r[0] for r in rows], [r[3] for r in rows], marker=".", label="p95")
    ax.set_xlabel("scanout line [-]")
    ax.set_ylabel("MTP error [px]")
    ax.set_title(title + ": error per scanout line")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, out_dir, "error_per_line", written)


def latency_spans(frames, out_dir, title, written):
    shown = frames[:STACKED_REFRESHES]
    rows = [[int(f["refresh"])] + [float(f[s]) for s in SPANS] for f in shown]
    write_series(out_dir, "latency_spans", ["refresh"] + SPANS, rows)
    fig, ax = plt.subplots(figsize=(9, 4))
    bottom = [0.0] * len(rows)
    for k, span in enumerate(SPANS):
        heights = [r[k + 1] for r in rows]
        ax.bar([r[0] for r in rows], heights, bottom=bottom, width=1.0, label=span[:-3])
        bottom = [b + h for b, h in zip(bottom, heights)]
    ax.set_xlabel("refresh [-]")
    ax.set_ylabel("latency, sensor to photon [ms]")
    ax.set_title(title + ": latency spans (first %d measured refreshes)" % len(rows))
    ax.set_ylim(0, 1.3 * max(bottom))  # room for the legend above the bars
    ax.legend(fontsize=8, ncol=5, loc="upper right")
    save(fig, out_dir, "latency_spans", written)


def frame_timeline(frames, out_dir, title, written):
    """Each of the first frames' path from the sensor sample to its photon, its spans end to end."""
    shown = frames[:TIMELINE_FRAMES]
    rows = []
    for f in shown:
        t = int(f["sensor_time_ns"]) * 1e-6
        for span in SPANS:
            rows.append((int(f["refresh"]), span[:-3], t, t + float(f[span])))
            t += float(f[span])
    write_series(out_dir, "frame_timeline", ["refresh", "span", "start_ms", "end_ms"], rows)
    fig, ax = plt.subplots(figsize=(9, 3.5))
    colours = {s[:-3]: plt.get_cmap("tab10")(k) for k, s in enumerate(SPANS)}
    refreshes = [int(f["refresh"]) for f in shown]
    for refresh, span, start, end in rows:
        ax.barh(refreshes.index(refresh), end - start, left=start, color=colours[span],
                label=span if refresh == refreshes[0] else None)
    for f in shown:
        ax.axvline(int(f["vblank_ns"]) * 1e-6, color="grey", lw=0.5, ls=":")
    ax.set_yticks(range(len(refreshes)))
    ax.set_yticklabels(["refresh %d" % r for r in refreshes])
    ax.set_xlabel("simulated time [ms] (dotted: vblanks)")
    ax.set_title(title + ": the first frames, sensor sample to photon")
    ax.legend(fontsize=8, ncol=5, loc="lower right")
    save(fig, out_dir, "frame_timeline", written)


def predict_relative(predict_rows, out_dir, title, written):
    baselines = sorted({r["predictor"] for r in predict_rows if r["predictor"].startswith("constant_velocity")})
    if not baselines:
        print("plot_results: no constant_velocity predictor in predict.csv: no relative plot", file=sys.stderr)
        return
    base = "constant_velocity:rate=reports" if "constant_velocity:rate=reports" in baselines else baselines[0]
    ref = {(r["timing"], r["horizon_ms"]): float(r["rms_deg"]) for r in predict_rows if r["predictor"] == base}
    rows = []
    for r in predict_rows:
        b = ref.get((r["timing"], r["horizon_ms"]))
        if b:
            rows.append((r["timing"], r["predictor"], float(r["horizon_ms"]), float(r["rms_deg"]), b,
                         100.0 * (float(r["rms_deg"]) / b - 1.0)))
    write_series(out_dir, "predict_relative",
                 ["timing", "predictor", "horizon_ms", "rms_deg", "baseline_rms_deg", "relative_pct"], rows)
    timings = sorted({r[0] for r in rows}, key=lambda t: t != "per_report")
    fig, axes = plt.subplots(1, len(timings), figsize=(5.5 * len(timings), 4.5), sharey=True, squeeze=False)
    for ax, timing in zip(axes[0], timings):
        for p in dict.fromkeys(r[1] for r in rows):
            pts = sorted((r[2], r[5]) for r in rows if r[0] == timing and r[1] == p)
            ax.plot([x for x, _ in pts], [y for _, y in pts], marker="o", label=p)
        ax.axhline(0, color="black", lw=0.8)
        ax.set_title(timing.replace("_", " "))
        ax.set_xlabel("horizon [ms]")
        ax.grid(True, alpha=0.3)
    axes[0][0].set_ylabel("RMS error relative to %s [%%]" % base)
    axes[0][-1].legend(fontsize=7)
    fig.suptitle(title)
    save(fig, out_dir, "predict_relative", written)


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    results, out_dir = argv[1], argv[2]
    with open(os.path.join(results, "summary.json")) as f:
        summary = json.load(f)
    written = []
    if summary.get("command") == "predict":
        predict_relative(read_csv(os.path.join(results, "predict.csv")), out_dir,
                         os.path.basename(summary.get("trace", results)), written)
    else:
        title = str(summary.get("experiment", os.path.basename(os.path.normpath(results))))
        frames_path, rows_path = os.path.join(results, "frames.csv"), os.path.join(results, "rows.csv")
        if os.path.exists(frames_path):
            frames = read_csv(frames_path)
            if frames:
                for plot in (error_over_time, error_cdf, latency_spans, frame_timeline):
                    plot(frames, out_dir, title, written)
            else:
                print("plot_results: frames.csv has no rows: no per-refresh plots", file=sys.stderr)
        else:
            print("plot_results: no frames.csv (frames_csv = false): no per-refresh plots", file=sys.stderr)
        if os.path.exists(rows_path):
            error_per_line(read_csv(rows_path), out_dir, title, written)
        else:
            print("plot_results: no rows.csv (rows_csv = false): no per-line plot", file=sys.stderr)
    for name in written:
        print(name)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
