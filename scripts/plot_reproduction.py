#!/usr/bin/python3
"""Figures of `rkse reproduce` from its CSV files: fig8.png and fig9.png in the output folder.

Run by rkse itself; by hand: /usr/bin/python3 scripts/plot_reproduction.py OUT_DIR
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else {}


def save(fig, path):
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=130)
    os.replace(tmp, path)
    plt.close(fig)


def fig8(out):
    d = read(os.path.join(out, "fig8.csv"))
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.semilogx(d["bandwidth_hz"], d["rkse_rms_um"], "b-", label="RKSE")
    ax.semilogx(d["bandwidth_hz"], d["sse_rms_um"], "r--", label="SSE")
    ax.semilogx(d["bandwidth_hz"], d["quantizer_rms_um"], "k:", label="quantizer")
    for key, color in (("rkse_rms_um", "b"), ("sse_rms_um", "r")):
        i = min(range(len(d[key])), key=d[key].__getitem__)
        ax.plot(d["bandwidth_hz"][i], d[key][i], color + "o")
        ax.annotate(f"{d[key][i]:.3f} um @ {d['bandwidth_hz'][i]:.0f} Hz", (d["bandwidth_hz"][i], d[key][i]),
                    textcoords="offset points", xytext=(5, -14), color=color, fontsize=8)
    ax.set_xlabel("estimator bandwidth f_n (Hz)")
    ax.set_ylabel("RMS(e_y) (um)")
    ax.set_title("Fig. 8: position estimation error vs. estimator bandwidth (r = 50 um)")
    ax.set_ylim(0, 1.6 * max(d["quantizer_rms_um"]))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    save(fig, os.path.join(out, "fig8.png"))


def fig9(out):
    d = read(os.path.join(out, "fig9.csv"))
    t = [x * 1e3 for x in d["t_s"]]
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for ax, key, title in ((axes[0], "rkse_y_hat_um", "(a) RKSE"), (axes[1], "sse_y_hat_um", "(b) SSE")):
        ax.plot(t, d["y_um"], "k-", lw=1.2, label="actual y")
        ax.step(t, d["y_q_um"], "g-", where="post", lw=0.8, label="quantized y_q")
        ax.plot(t, d[key], "b-" if "rkse" in key else "r-", lw=1, label="estimate y_hat")
        if "rkse" in key:
            rt = [ti for ti, f in zip(t, d["transition_reset"]) if f > 0]
            ry = [yi for yi, f in zip(d[key], d["transition_reset"]) if f > 0]
            ax.plot(rt, ry, "m.", ms=4, label="transition reset")
        ax.set_ylabel("position (um)")
        ax.set_title(f"Fig. 9 {title}: time response of the position estimate (r = 50 um)")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    axes[1].set_xlabel("time (ms)")
    fig.tight_layout()
    save(fig, os.path.join(out, "fig9.png"))


if __name__ == "__main__":
    out_dir = sys.argv[1]
    fig8(out_dir)
    fig9(out_dir)
