#!/usr/bin/env python3
"""predict_loo.py MTPSIM OUT_DIR [PREDICTORS]: leave-one-user-out cross-validation of `mtpsim predict` on
../shared/traces/train/ (12 users, 4 files each): for each user, the tuned keys are fitted on the other 11
users' files (--train) and scored on that user's (--test); then every fold's pooled rows are pooled again,
each weighted by its predictions, and the spread of the folds' gains over constant velocity is printed
(min, median, max, per predictor, horizon and timing). Deterministic: mtpsim's runs are, and the folds go
in user order. Needs only the standard library."""
import csv
import os
import subprocess
import sys
from collections import defaultdict

DEFAULT = ("none,constant_velocity:rate=reports,double_exponential:alpha=tuned,"
           "adaptive_linear:forgetting=tuned")


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    mtpsim, out = argv[1], argv[2]
    predictors = argv[3] if len(argv) > 3 else DEFAULT
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "traces", "train",
                        "nasrabadi2019", "Traces")
    root = os.environ.get("MTPSIM_TRAIN_DIR", root)
    users = sorted(u for u in os.listdir(root) if os.path.isdir(os.path.join(root, u)))
    files = {u: sorted(os.path.join(root, u, f) for f in os.listdir(os.path.join(root, u)) if f.endswith(".csv"))
             for u in users}
    sums = defaultdict(lambda: [0.0, 0])  # (predictor, h, timing) -> [sum n*rms^2, n]
    fold_rms = defaultdict(dict)  # (h, timing) -> {(user, predictor): rms}
    for u in users:
        train = [f for v in users if v != u for f in files[v]]
        d = os.path.join(out, "loo-" + u)
        cmd = [mtpsim, "predict", "--format", "nasrabadi", "--horizons", "20,50", "--predictors", predictors,
               "--train", ",".join(train), "--test", ",".join(files[u]), "-o", d, "--python", "/nonexistent"]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with open(os.path.join(d, "predict_pooled.csv"), newline="") as f:
            for row in csv.DictReader(f):
                key = (row["predictor"], row["horizon_ms"], row["timing"])
                n, rms = int(row["predictions"]), float(row["rms_deg"])
                sums[key][0] += n * rms * rms
                sums[key][1] += n
                fold_rms[(row["horizon_ms"], row["timing"])][(u, row["predictor"])] = rms
        print("fold", u, "done", file=sys.stderr)
    base = "constant_velocity:rate=reports"
    print("leave-one-user-out over %d users (%s)" % (len(users), predictors))
    print("%-40s %4s %-10s %8s %7s   fold gains %% (min / median / max)" % ("predictor", "h", "timing", "rms deg",
                                                                         "gain %"))
    for (p, h, t), (s, n) in sums.items():
        rms = (s / n) ** 0.5
        cs, cn = sums[(base, h, t)]
        gain = 100 * (1 - rms / (cs / cn) ** 0.5)
        g = sorted(100 * (1 - fold_rms[(h, t)][(u, p)] / fold_rms[(h, t)][(u, base)]) for u in users)
        print("%-40s %4s %-10s %8.4f %7.2f   %6.2f / %6.2f / %6.2f" % (p, h, t, rms, gain, g[0], g[len(g) // 2],
                                                                     g[-1]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
