#!/usr/bin/python3
"""Figure of `rkse replay --plot`: counts, estimate (and truth) against time, a zoom on a stretch
around a velocity reversal, the velocity estimate, and (with a truth column) the errors.

Usage: plot_replay.py TRACE.csv OUT.png TITLE
TRACE.csv is the replay's trace: t_s,y_q_um,y_hat_um,v_hat_mps[,y_true_um][,v_true_mps].
Exit status 1 with one line on stderr when there is nothing to plot.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

MAX_POINTS = 20000  # per line in the full-length panels (stride decimation)


def load(path):
    with open(path) as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.shape[0] < 2:
        sys.exit("plot_replay.py: fewer than 2 rows: nothing to plot")
    return {n: data[:, i] for i, n in enumerate(names)}


def moving_average(x, w):
    if w <= 1:
        return x
    c = np.cumsum(np.insert(x, 0, 0.0))
    m = (c[w:] - c[:-w]) / w
    return np.concatenate([np.full(w // 2, m[0]), m, np.full(len(x) - len(m) - w // 2, m[-1])])


def reversal(t, y, v, delta):
    """Index of the clearest velocity reversal and the zoom window (i0, i1) around it."""
    n = len(t)
    vs = moving_average(v, max(1, n // 200))
    s = np.sign(vs)
    crossings = np.nonzero(s[1:] * s[:-1] < 0)[0] + 1
    half = max(1, n // 20)
    best, score = n // 2, -1.0
    for i in crossings:
        before = np.max(np.abs(vs[max(0, i - half):i]))
        after = np.max(np.abs(vs[i:min(n, i + half)]))
        if min(before, after) > score:
            best, score = i, min(before, after)
    # Out to where the estimate is 8 cells from the turning point, at most n/20 samples each side.
    reach = 8 * delta
    i0 = best
    while i0 > 0 and best - i0 < half and abs(y[i0] - y[best]) < reach:
        i0 -= 1
    i1 = best
    while i1 < n - 1 and i1 - best < half and abs(y[i1] - y[best]) < reach:
        i1 += 1
    if i1 - i0 < 20:
        i0, i1 = max(0, best - 10), min(n - 1, best + 10)
    return best, i0, i1


def main():
    if len(sys.argv) != 4:
        sys.exit("usage: plot_replay.py TRACE.csv OUT.png TITLE")
    d = load(sys.argv[1])
    t, yq, yh, vh = d["t_s"], d["y_q_um"], d["y_hat_um"], d["v_hat_mps"]
    yt, vt = d.get("y_true_um"), d.get("v_true_mps")
    steps = np.abs(np.diff(yq))
    delta = np.min(steps[steps > 0]) if np.any(steps > 0) else 1.0
    stride = max(1, len(t) // MAX_POINTS)
    best, i0, i1 = reversal(t, yh, vh, delta)

    panels = 4 if yt is not None else 3
    fig, ax = plt.subplots(panels, 1, figsize=(10, 2.8 * panels), constrained_layout=True)
    fig.suptitle(sys.argv[3], fontsize=10)

    sl = slice(None, None, stride)
    ax[0].step(t[sl], yq[sl], where="post", color="0.6", lw=0.8, label="encoder y_q")
    ax[0].plot(t[sl], yh[sl], color="C0", lw=0.8, label="estimate")
    if yt is not None:
        ax[0].plot(t[sl], yt[sl], color="C3", lw=0.6, ls="--", label="truth")
    ax[0].axvspan(t[i0], t[i1], color="C2", alpha=0.15, label="zoom")
    ax[0].set_ylabel("position (um)")
    ax[0].legend(loc="best", fontsize=8)

    z = slice(i0, i1 + 1)
    ax[1].step(t[z] * 1e3, yq[z], where="post", color="0.6", lw=1.0, label="encoder y_q")
    ax[1].plot(t[z] * 1e3, yh[z], color="C0", lw=1.0, marker=".", ms=2, label="estimate")
    if yt is not None:
        ax[1].plot(t[z] * 1e3, yt[z], color="C3", lw=0.8, ls="--", label="truth")
    ax[1].axvline(t[best] * 1e3, color="C2", lw=0.6)
    ax[1].set_xlabel("time (ms)")
    ax[1].set_ylabel("position (um)")
    ax[1].set_title("zoom around a velocity reversal", fontsize=9)
    ax[1].legend(loc="best", fontsize=8)

    ax[2].plot(t[sl], vh[sl] * 1e3, color="C0", lw=0.8, label="estimate")
    if vt is not None:
        ax[2].plot(t[sl], vt[sl] * 1e3, color="C3", lw=0.6, ls="--", label="truth")
    ax[2].set_ylabel("velocity (mm/s)")
    ax[2].legend(loc="best", fontsize=8)

    if yt is not None:
        ax[3].plot(t[sl], (yq - yt)[sl], color="0.6", lw=0.6, label="encoder y_q - truth")
        ax[3].plot(t[sl], (yh - yt)[sl], color="C0", lw=0.8, label="estimate - truth")
        ax[3].set_ylabel("error (um)")
        ax[3].legend(loc="best", fontsize=8)
    ax[-1].set_xlabel("time (s)")
    fig.savefig(sys.argv[2], format="png", dpi=110)


if __name__ == "__main__":
    main()
