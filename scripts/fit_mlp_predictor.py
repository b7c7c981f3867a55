#!/usr/bin/env python3
"""fit_mlp_predictor.py: fits the learned predictor's weights (tracking/mlp_predictor.h) on
../shared/traces/train/ only, seeded and single-threaded, so it reproduces; writes them as a C++ header.

  /usr/bin/python3 scripts/fit_mlp_predictor.py --out tracking/mlp_predictor_weights.h   # the committed fit
  /usr/bin/python3 scripts/fit_mlp_predictor.py --loo       # leave-one-user-out: each fold's gain, spread
  /usr/bin/python3 scripts/fit_mlp_predictor.py --smoke --out DIR/w.h   # CI: two files, one epoch

The model (as tracking/mlp_predictor.cpp evaluates it): at a report, the last N world-frame rates ω_0 (the
newest) … ω_{N−1} between reports (deg/s; a report under 0.5 ms after the one the last rate ended at waits
for the next, as the C++ does); for a horizon h, x = (ω_i / S, (h / H)·ω_i / S), S = 100 deg/s, H = 50 ms;
the mean rate over the horizon is ω_0 + S·W2·tanh(W1·x) (h at most the longest horizon fitted) (no biases: the correction is odd in the rates, 0
for a still head, and bounded by S·Σ|W2|), and the prediction turns the newest report by it over h. Fitted
by Adam on Σ h²‖ω̄_true − ω̂‖² (the squared angle error), h drawn uniformly in (1 ms, the longest horizon) per sample,
truth the recording slerped at t + h (--max-horizon-ms, --rates N, --hidden, --epochs). Needs numpy."""
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import argparse  # noqa: E402
import sys  # noqa: E402

import numpy as np  # noqa: E402

N, HIDDEN, S, H = 6, 24, 100.0, 0.05
MIN_INTERVAL = 0.0005
SEED = 1


def read(path):
    rows = np.loadtxt(path, delimiter=",", usecols=range(5), ndmin=2)
    t = rows[:, 0]
    q = rows[:, [4, 1, 2, 3]]  # w, x, y, z
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    keep = np.concatenate([[True], np.diff(t) > 0])  # a repeated or older time is dropped
    return t[keep], q[keep]


def qmul(a, b):
    w1, x1, y1, z1 = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    w2, x2, y2, z2 = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return np.stack([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2], axis=-1)


def conj(q):
    return q * np.array([1, -1, -1, -1])


def log(q):  # rotation vector (rad) of unit q, the short way
    q = np.where(q[..., :1] < 0, -q, q)
    v = q[..., 1:]
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    ang = 2 * np.arctan2(n, q[..., :1])
    return np.where(n > 1e-300, v / np.maximum(n, 1e-300) * ang, 2 * v)


def exp(r):
    a = np.linalg.norm(r, axis=-1, keepdims=True)
    s = np.where(a > 1e-12, np.sin(a / 2) / np.maximum(a, 1e-300), 0.5)
    return np.concatenate([np.cos(a / 2), r * s], axis=-1)


def slerp_at(t, q, at):
    j = np.clip(np.searchsorted(t, at, side="right"), 1, len(t) - 1)
    a = ((at - t[j - 1]) / (t[j] - t[j - 1]))[:, None]
    d = log(qmul(conj(q[j - 1]), q[j]))
    return qmul(q[j - 1], exp(d * a))


def rate_history(t, q):
    """Per report: the last N rates (deg/s, newest first) as the C++ keeps them, and whether N exist."""
    hist = np.zeros((len(t), N, 3))
    ok = np.zeros(len(t), bool)
    rates = []
    anchor = 0
    for k in range(1, len(t)):
        dt = t[k] - t[anchor]
        if dt >= MIN_INTERVAL:
            rates.insert(0, np.degrees(log(qmul(q[k], conj(q[anchor])))) / dt)
            del rates[N:]
            anchor = k
        if len(rates) == N:
            hist[k] = rates
            ok[k] = True
    return hist, ok


MAX_H = 0.12  # s, the longest horizon drawn


def samples(files, rng, per_report):
    xs, ys, hs = [], [], []
    for t, q in files:
        hist, ok = rate_history(t, q)
        for _ in range(per_report):
            h = rng.uniform(0.001, MAX_H, len(t))
            use = ok & (t + h <= t[-1])
            k = np.nonzero(use)[0]
            truth = slerp_at(t, q, t[k] + h[k])
            ys.append(np.degrees(log(qmul(truth, conj(q[k])))) / h[k][:, None])
            xs.append(hist[k])
            hs.append(h[k])
    return np.concatenate(xs), np.concatenate(ys), np.concatenate(hs)


def features(hist, h):
    h = np.minimum(h, MAX_H)  # beyond the fitted horizons the network's rate at the longest is held
    r = hist.reshape(len(hist), -1) / S
    return np.concatenate([r, r * (h / H)[:, None]], axis=1)


def predict_rate(w1, w2, hist, h):
    return hist[:, 0] + S * (np.tanh(features(hist, h) @ w1.T) @ w2.T)


def fit(files, epochs, seed=SEED, verbose=True):
    rng = np.random.default_rng(seed)
    hist, y, h = samples(files, rng, 2)
    x = features(hist, h)
    target = (y - hist[:, 0]) / S  # the correction, in units of S
    wgt = (h / H)[:, None] ** 2
    w1 = rng.normal(0, 1 / np.sqrt(x.shape[1]), (HIDDEN, x.shape[1]))
    w2 = np.zeros((3, HIDDEN))
    params = [w1, w2]
    m = [np.zeros_like(p) for p in params]
    v = [np.zeros_like(p) for p in params]
    lr, b1, b2, step, batch = 3e-3, 0.9, 0.999, 0, 2048
    for epoch in range(epochs):
        order = rng.permutation(len(x))
        for s in range(0, len(x), batch):
            i = order[s:s + batch]
            a = np.tanh(x[i] @ w1.T)
            e = (a @ w2.T - target[i]) * wgt[i]
            g2 = e.T @ a / len(i)
            g1 = ((e @ w2) * (1 - a * a)).T @ x[i] / len(i)
            step += 1
            for p, g, mm, vv in zip(params, [g1, g2], m, v):
                mm *= b1
                mm += (1 - b1) * g
                vv *= b2
                vv += (1 - b2) * g * g
                p -= lr * (mm / (1 - b1 ** step)) / (np.sqrt(vv / (1 - b2 ** step)) + 1e-12)
        if verbose:
            loss = np.mean(((np.tanh(x @ w1.T) @ w2.T - target) ** 2) * wgt)
            print("  epoch %d: weighted loss %.6g" % (epoch + 1, loss), file=sys.stderr)
    return w1, w2


def score(files, w1, w2, horizon):
    """Per-report RMS angle error (deg) at `horizon` of the MLP and of constant velocity, pooled."""
    se_m = se_cv = 0.0
    n = 0
    for t, q in files:
        hist, ok = rate_history(t, q)
        use = ok & (t + horizon <= t[-1])
        k = np.nonzero(use)[0]
        truth = slerp_at(t, q, t[k] + horizon)
        hh = np.full(len(k), horizon)
        for rate, acc in ((predict_rate(w1, w2, hist[k], hh), "m"), (hist[k][:, 0], "cv")):
            pred = qmul(exp(np.radians(rate) * horizon), q[k])
            e = np.degrees(np.linalg.norm(log(qmul(pred, conj(truth))), axis=1))
            if acc == "m":
                se_m += np.sum(e * e)
            else:
                se_cv += np.sum(e * e)
        n += len(k)
    return np.sqrt(se_m / n), np.sqrt(se_cv / n), n


def header(w1, w2, command):
    def arr(name, w):
        vals = ",\n    ".join(", ".join(repr(float(v)) for v in row) for row in w)
        return "inline constexpr double %s[%d][%d] = {\n    %s};\n" % (name, w.shape[0], w.shape[1],
                                                                     vals.replace(", ", ", ").replace(
                                                                         ",\n    ", "},\n    {")
                                                                     .join(["{", "}"]))
    return ("// mlp_predictor_weights.h: the learned predictor's weights (tracking/mlp_predictor.h), generated.\n"
            "// Source: fitted on ../shared/traces/train/ only by scripts/fit_mlp_predictor.py (seed %d); reproduce:\n"
            "//   %s\n"
            "#pragma once\n// clang-format off\n\nnamespace mtp::tracking::mlp {\n\n"
            "inline constexpr int kRates = %d, kHidden = %d;\n"
            "inline constexpr double kRateScale = %r, kHorizonScale = %r;  // deg/s, s\n"
            "inline constexpr double kFitHorizon = %r;  // s: the longest horizon fitted\n"
            % (SEED, command, N, HIDDEN, S, H, MAX_H) + arr("kW1", w1) + arr("kW2", w2) +
            "\n}  // namespace mtp::tracking::mlp\n// clang-format on\n")


def main():
    global N, HIDDEN, MAX_H
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--train-dir", default=os.path.join(here, "..", "..", "shared", "traces", "train",
                                                          "nasrabadi2019", "Traces"))
    ap.add_argument("--out")
    ap.add_argument("--epochs", type=int, default=8)
    ap.add_argument("--loo", action="store_true")
    ap.add_argument("--smoke", action="store_true")
    ap.add_argument("--rates", type=int, default=N)
    ap.add_argument("--hidden", type=int, default=HIDDEN)
    ap.add_argument("--max-horizon-ms", type=float, default=MAX_H * 1e3)
    a = ap.parse_args()
    N, HIDDEN, MAX_H = a.rates, a.hidden, a.max_horizon_ms / 1e3
    users = sorted(u for u in os.listdir(a.train_dir) if os.path.isdir(os.path.join(a.train_dir, u)))
    data = {u: [read(os.path.join(a.train_dir, u, f)) for f in sorted(os.listdir(os.path.join(a.train_dir, u)))
                if f.endswith(".csv")] for u in users}
    if a.smoke:
        data = {users[0]: data[users[0]][:2]}
        a.epochs = 1
    if a.loo:
        print("leave-one-user-out, %d users, %d epochs: per-report RMS (deg) and gain over constant velocity"
              % (len(users), a.epochs))
        for horizon in (0.02, 0.05):
            gains, tot = [], [0.0, 0.0, 0]
            for u in users:
                w1, w2 = fit([f for v in users if v != u for f in data[v]], a.epochs, verbose=False)
                m, cv, n = score(data[u], w1, w2, horizon)
                gains.append(100 * (1 - m / cv))
                tot[0] += n * m * m
                tot[1] += n * cv * cv
                tot[2] += n
                print("  %2d ms, held out %s: mlp %.4f, cv %.4f, gain %.2f%%" % (horizon * 1e3, u, m, cv, gains[-1]))
            g = sorted(gains)
            print("%2d ms pooled: mlp %.4f, cv %.4f, gain %.2f%%; folds min %.2f%%, median %.2f%%, max %.2f%%"
                  % (horizon * 1e3, np.sqrt(tot[0] / tot[2]), np.sqrt(tot[1] / tot[2]),
                     100 * (1 - np.sqrt(tot[0] / tot[1])), g[0], g[len(g) // 2], g[-1]))
        return 0
    files = [f for u in sorted(data) for f in data[u]]
    w1, w2 = fit(files, a.epochs)
    for horizon in (0.02, 0.05):
        m, cv, _ = score(files, w1, w2, horizon)
        print("train, %d ms per report: mlp %.4f deg, cv %.4f deg, gain %.2f%%" % (horizon * 1e3, m, cv,
                                                                                 100 * (1 - m / cv)))
    if a.out:
        cmd = ("/usr/bin/python3 scripts/fit_mlp_predictor.py --out tracking/mlp_predictor_weights.h\n"
               "//   --epochs %d --rates %d --hidden %d --max-horizon-ms %g" % (a.epochs, N, HIDDEN, MAX_H * 1e3))
        with open(a.out, "w") as f:
            f.write(header(w1, w2, cmd if not a.smoke else "(smoke fit)"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
