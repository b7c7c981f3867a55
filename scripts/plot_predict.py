#!/usr/bin/env python3
"""plot_predict.py CSV PNG [TITLE]: RMS angular error against horizon, one line per predictor, one panel
per timing (per report, display), from the predict.csv that `mtpsim predict` writes. Needs matplotlib."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) < 3:
        print("usage: plot_predict.py CSV PNG [TITLE]", file=sys.stderr)
        return 2
    series = {}  # (timing, predictor) -> [(h, rms)]
    with open(argv[1], newline="") as f:
        for row in csv.DictReader(f):
            key = (row["timing"], row["predictor"])
            series.setdefault(key, []).append((float(row["horizon_ms"]), float(row["rms_deg"])))
    timings = ["per_report", "display"]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
    for ax, timing in zip(axes, timings):
        for (t, predictor), points in series.items():
            if t != timing:
                continue
            points.sort()
            ax.plot([p[0] for p in points], [p[1] for p in points], marker="o", label=predictor)
        ax.set_title(timing.replace("_", " "))
        ax.set_xlabel("horizon [ms]")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("RMS angular error [deg]")
    axes[1].legend(fontsize=8)
    if len(argv) > 3:
        fig.suptitle(argv[3])
    fig.tight_layout()
    fig.savefig(argv[2], dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
