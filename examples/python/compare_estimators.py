#!/usr/bin/python3
"""Compare SSE, RKSE and the kinematic Kalman filter on one simulated run, from Python.

Simulates a scenario (the paper's stage, encoder and accelerometer; scenarios/paper.toml by
default), runs the three estimators over its encoder counts and accelerometer samples, prints
the RMS and peak of each position error and the velocity RMS, and saves a figure.

  PYTHONPATH=build/python /usr/bin/python3 examples/python/compare_estimators.py \\
      [scenario.toml] [--seed N] [--from-s 0.05] [--out compare_estimators.png]
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # the figure goes to a file: no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import rkse  # noqa: E402

DEFAULT_SCENARIO = pathlib.Path(__file__).resolve().parents[2] / "scenarios" / "paper.toml"


def rms(x):
    return float(np.sqrt(np.mean(np.square(x))))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", nargs="?", default=str(DEFAULT_SCENARIO), help="scenario TOML (default: %(default)s)")
    ap.add_argument("--seed", type=int, default=None, help="noise seed (default: the scenario's)")
    ap.add_argument("--from-s", type=float, default=0.0, help="errors counted from this time on, s")
    ap.add_argument("--out", default="compare_estimators.png", help="figure (PNG)")
    args = ap.parse_args()

    sc = rkse.load_scenario(args.scenario)
    tr = rkse.simulate(args.scenario, seed=args.seed)
    if not tr["run"]["ok"]:
        raise SystemExit(f"compare_estimators: the simulation stopped early: {tr['run']}")
    delta = sc["encoder"]["resolution_um"]
    period = sc["loop"]["estimator_period_s"]
    kin = rkse.design_kinematic(bandwidth_hz=sc["estimator"]["bandwidth_hz"], zeta=sc["estimator"]["zeta"],
                                resolution_um=delta, step_s=period)
    # The Kalman filter is told the accelerometer's noise as the run shows it: the variance of
    # a_m - a per sample, as a density q_a = sigma^2 h of a sample held over the period h.
    sigma2 = float(np.var(tr["a_m_mps2"] - tr["a_mps2"]))
    kkf = rkse.design_kalman(accel_noise_psd_m2ps3=sigma2 * period, resolution_um=delta, step_s=period)
    estimators = {"sse": rkse.Sse(kin), "rkse": rkse.Rkse(kin), "kkf": rkse.Kkf(kkf)}

    window = tr["t_s"] >= args.from_s
    t = tr["t_s"]
    rows, errors = [], {}
    for name, est in estimators.items():
        out = est.run(tr["count"], tr["a_m_mps2"], t)
        e_y = out["y_hat_um"] - tr["y_um"]
        e_v = out["v_hat_mps"] - tr["v_mps"]
        errors[name] = e_y
        rows.append((name, rms(e_y[window]), float(np.max(np.abs(e_y[window]))), 1e3 * rms(e_v[window])))
    e_q = tr["y_q_um"] - tr["y_um"]
    rows.append(("y_q", rms(e_q[window]), float(np.max(np.abs(e_q[window]))), float("nan")))

    print(f"{sc['scenario']['name']}: {len(t)} samples, t >= {args.from_s:g} s, f_n = {kin.spec['bandwidth_hz']:g} Hz, "
          f"Delta = {delta:g} um")
    print(f"{'estimator':<10}{'RMS e_y [um]':>14}{'max|e_y| [um]':>15}{'RMS e_v [mm/s]':>16}")
    for name, r, m, v in rows:
        print(f"{name:<10}{r:>14.4f}{m:>15.4f}{v:>16.4f}")

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    top.plot(t, tr["y_um"], "k", lw=1, label="y")
    top.step(t, tr["y_q_um"], "0.6", lw=0.8, where="post", label="y_q")
    top.set_ylabel("position [um]")
    top.legend(loc="upper right")
    for name, e in errors.items():
        bottom.plot(t, e, lw=0.8, label=name)
    bottom.plot(t, e_q, "0.6", lw=0.6, label="y_q")
    bottom.set_xlabel("t [s]")
    bottom.set_ylabel("e_y = y_hat - y [um]")
    bottom.legend(loc="upper right", ncol=4)
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
