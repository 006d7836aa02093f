#!/usr/bin/python3
"""Figures of `rkse reproduce` from its CSV files: fig8.png ... fig12.png in the output folder.

Each figure is drawn only when its CSV exists (`--only table3` writes fig8/fig9, `--only closed_loop`
fig10-fig12).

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
    # The columns name the estimators as the registry does (rkse_paper, sse_paper in the paper's form).
    rk, ss = [k for k in d if k.endswith("_rms_um") and k != "quantizer_rms_um"]
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.semilogx(d["bandwidth_hz"], d[rk], "b-", label=rk[:-len("_rms_um")] + " (RKSE)")
    ax.semilogx(d["bandwidth_hz"], d[ss], "r--", label=ss[:-len("_rms_um")] + " (SSE)")
    ax.semilogx(d["bandwidth_hz"], d["quantizer_rms_um"], "k:", label="quantizer")
    for key, color in ((rk, "b"), (ss, "r")):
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
    rk, ss = [k for k in d if k.endswith("_y_hat_um")]
    for ax, key, title in ((axes[0], rk, "(a) RKSE, " + rk[:-len("_y_hat_um")]), (axes[1], ss, "(b) SSE, " + ss[:-len("_y_hat_um")])):
        ax.plot(t, d["y_um"], "k-", lw=1.2, label="actual y")
        ax.step(t, d["y_q_um"], "g-", where="post", lw=0.8, label="quantized y_q")
        ax.plot(t, d[key], "b-" if key == rk else "r-", lw=1, label="estimate y_hat")
        if key == rk:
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


def fig10(out):
    d = read(os.path.join(out, "fig10.csv"))
    t = [x * 1e3 for x in d["t_s"]]
    fig, axes = plt.subplots(3, 2, figsize=(11, 7.5), sharex=True)
    for col, (p, title, color) in enumerate((("a", "(a) Exp A: accelerometer, RKSE", "b"),
                                             ("b", "(b) Exp B: no accelerometer, SSE", "r"))):
        ax = axes[0][col]
        ax.plot(t, d[p + "_y_r_um"], "k--", lw=1, label="y_r")
        ax.plot(t, d[p + "_y_um"], color + "-", lw=0.9, label="y")
        ax.set_ylabel("position (um)")
        ax.set_title(title, fontsize=10)
        ax.legend(loc="upper right", fontsize=8)
        ax = axes[1][col]
        ax.plot(t, d[p + "_u_v"], color + "-", lw=0.7)
        ax.set_ylabel("u (V)")
        ax = axes[2][col]
        ax.plot(t, d[p + "_e_t_um"], color + "-", lw=0.7)
        ax.set_ylabel("e_t (um)")
        ax.set_xlabel("time (ms)")
    for row in range(1, 3):
        lo = min(min(axes[row][0].get_ylim()[0], axes[row][1].get_ylim()[0]), 0)
        hi = max(axes[row][0].get_ylim()[1], axes[row][1].get_ylim()[1])
        for col in range(2):
            axes[row][col].set_ylim(lo, hi)
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
    fig.suptitle("Fig. 10: position tracking, r = 50 um (simulation)")
    fig.tight_layout()
    save(fig, os.path.join(out, "fig10.png"))


def fig11(out):
    d = read(os.path.join(out, "fig11.csv"))
    fig, axes = plt.subplots(2, 2, figsize=(9, 6.5), sharex=True)
    panels = (("rms_et_um", "RMS(e_t) (um)"), ("max_et_um", "max|e_t| (um)"), ("rms_u_v", "RMS(u) (V)"), ("max_u_v", "max|u| (V)"))
    for ax, (key, label) in zip(axes.flat, panels):
        ax.plot(d["r_um"], d["a_" + key], "bo-", label="Exp A")
        ax.plot(d["r_um"], d["b_" + key], "rs--", label="Exp B")
        ax.set_ylabel(label)
        ax.set_ylim(bottom=0)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel("reference amplitude r (um)")
    fig.suptitle("Fig. 11: tracking performance against r (simulation)")
    fig.tight_layout()
    save(fig, os.path.join(out, "fig11.png"))


def fig12(out):
    d = read(os.path.join(out, "fig12.csv"))
    m = d["payload_kg"][0] if d.get("payload_kg") else 1
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.plot(d["r_um"], d["a_rms_et_um_no_payload"], "bo-", label="Exp A, no payload")
    ax.plot(d["r_um"], d["a_rms_et_um_payload"], "b^:", label=f"Exp A, {m:g} kg payload")
    ax.plot(d["r_um"], d["b_rms_et_um_no_payload"], "rs--", label="Exp B, no payload")
    ax.plot(d["r_um"], d["b_rms_et_um_payload"], "rv:", label=f"Exp B, {m:g} kg payload")
    ax.set_xlabel("reference amplitude r (um)")
    ax.set_ylabel("RMS(e_t) (um)")
    ax.set_ylim(bottom=0)
    ax.set_title("Fig. 12: RMS(e_t) with and without payload (simulation)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    save(fig, os.path.join(out, "fig12.png"))


def fig_rates(out):
    """RMS(e_y) / Delta against the cells moved per estimator sample (|v| h / Delta) over every
    scenario of the estimator comparison (rates.csv)."""
    with open(os.path.join(out, "rates.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    fig, ax = plt.subplots(figsize=(7.5, 4.6))
    styles = (("quantizer_rms_um", "raw encoder", "k", "x"), ("sse_paper_rms_um", "sse_paper", "r", "v"),
              ("rkse_paper_rms_um", "rkse_paper", "m", "s"), ("kkf_rms_um", "kkf", "g", "^"),
              ("sse_rms_um", "sse", "orange", "D"),
              ("rkse_rms_um", "rkse", "b", "o"),
              ("rkse_edge_rms_um", "rkse_edge (edge times)", "c", "P"),
              ("rkse_ct_rms_um", "rkse_ct (crossing time)", "purple", "*"),
              ("rkse_ct_edge_rms_um", "rkse_ct_edge", "brown", "X"),
              ("bayes_rms_um", "bayes (reference)", "k", "_"))
    floor = 1e-3  # the 1 us scenarios move < 0.01 cells per sample: drawn at this abscissa
    for key, label, color, marker in styles:
        if key not in rows[0]:
            continue  # an older rates.csv without this estimator
        pts = sorted((max(float(r["cells_per_sample"]), floor), float(r[key]) / float(r["resolution_um"]))
                     for r in rows if r[key])
        ax.loglog([p[0] for p in pts], [p[1] for p in pts], linestyle="none", marker=marker, color=color,
                  label=label, alpha=0.8, markersize=5, markerfacecolor="none" if marker in "sDo" else color)
    ax.set_xlabel("|v| h / Delta: encoder cells moved per estimator sample (max over the window)")
    ax.set_ylabel("RMS(e_y) / Delta")
    ax.set_title("Estimators against speed and sample rate (estimators.json, every scenario)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    save(fig, os.path.join(out, "fig_rates.png"))


if __name__ == "__main__":
    out_dir = sys.argv[1]
    for name, draw in (("fig8", fig8), ("fig9", fig9), ("fig10", fig10), ("fig11", fig11), ("fig12", fig12)):
        if os.path.exists(os.path.join(out_dir, name + ".csv")):
            draw(out_dir)
    if os.path.exists(os.path.join(out_dir, "rates.csv")):
        fig_rates(out_dir)
