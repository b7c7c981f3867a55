#!/usr/bin/env python3
"""plot_calibrate.py CSV PNG [TITLE]: the log's and the fitted run's quantiles of each span (5 % to 95 %),
one panel per span, from the calibration.csv that `mtpsim calibrate --plot` writes. Needs matplotlib."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) < 3:
        sys.exit("usage: plot_calibrate.py CSV PNG [TITLE]")
    spans = {}
    with open(sys.argv[1], newline="") as f:
        for row in csv.DictReader(f):
            if not row["statistic"].startswith("q"):
                continue
            level = int(row["statistic"][1:])
            spans.setdefault(row["span"], []).append((level, float(row["log_ms"]), float(row["fitted_ms"])))
    fig, axes = plt.subplots(1, len(spans), figsize=(4 * len(spans), 3.5), squeeze=False)
    for ax, (name, rows) in zip(axes[0], spans.items()):
        rows.sort()
        ax.plot([r[0] for r in rows], [r[1] for r in rows], "o-", label="log")
        ax.plot([r[0] for r in rows], [r[2] for r in rows], "s--", label="fitted run")
        ax.set_title(name)
        ax.set_xlabel("quantile (%)")
        ax.set_ylabel("ms")
        ax.grid(True, alpha=0.3)
        ax.legend()
    if len(sys.argv) > 3:
        fig.suptitle(sys.argv[3])
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=100)


if __name__ == "__main__":
    main()
