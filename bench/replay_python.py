#!/usr/bin/python3
"""Benchmark (not a test): rkse.replay over 10^6 samples against `rkse replay` on the same log.

    PYTHONPATH=build/python /usr/bin/python3 bench/replay_python.py [--rkse build/bin/rkse] [--estimators rkse,kkf]

Writes a 10^6-row log (50 s at 20 kHz: 3 Hz 2 mm + 40 Hz 100 um, 10 um cells, accelerometer
noise 0.38 m/s^2) to a temporary folder and times, best of --repeat runs each:
  cli     rkse replay --estimator E --input LOG --output - > /dev/null   (the whole command)
  parse   rkse.read_log(LOG): the command line's CSV reader alone
  python  rkse.replay(t_s, y_q_um, a_m_mps2, E) on the arrays
and prints python / (cli - parse), the issue's target being <= 1.5 (docs/performance.md).
"""
import argparse
import os
import pathlib
import subprocess
import tempfile
import time

import numpy as np

import rkse


def log_arrays(n):
    t = np.arange(n) * 5e-5
    w1, w2 = 2 * np.pi * 3, 2 * np.pi * 40
    y = 2000 * np.sin(w1 * t) + 100 * np.sin(w2 * t)
    a = -(2000 * w1 ** 2 * np.sin(w1 * t) + 100 * w2 ** 2 * np.sin(w2 * t)) * 1e-6
    return t, np.round(y / 10) * 10, a + 0.38 * np.random.default_rng(1).standard_normal(n)


def best(repeat, f):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rkse", default=str(pathlib.Path(__file__).resolve().parents[1] / "build" / "bin" / "rkse"))
    ap.add_argument("--samples", type=int, default=1_000_000)
    ap.add_argument("--estimators", default="sse,rkse,kkf,pll,diff")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    t, y, a = log_arrays(args.samples)
    with tempfile.TemporaryDirectory() as tmp:
        log = os.path.join(tmp, "log.csv")
        with open(log, "w") as f:
            f.write("t_s,y_q_um,a_m_mps2\n")
            f.writelines(f"{ti!r},{yi!r},{ai!r}\n" for ti, yi, ai in zip(t.tolist(), y.tolist(), a.tolist()))
        parsed = rkse.read_log(log)
        assert all(np.array_equal(parsed[k], v) for k, v in [("t_s", t), ("y_q_um", y), ("a_m_mps2", a)])
        parse = best(args.repeat, lambda: rkse.read_log(log))
        print(f"{args.samples} samples, {os.path.getsize(log) / 1e6:.1f} MB log; best of {args.repeat}; "
              f"parse (rkse.read_log) {parse * 1e3:.0f} ms")
        print(f"{'estimator':9} {'cli ms':>8} {'cli-parse':>10} {'python ms':>10} {'python/(cli-parse)':>19}")
        for e in args.estimators.split(","):
            def run_cli():
                subprocess.run([args.rkse, "replay", "--estimator", e, "--input", log, "--output", "-"], check=True,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            cli = best(args.repeat, run_cli)
            py = best(args.repeat, lambda: rkse.replay(t, y, a, e))
            print(f"{e:9} {cli * 1e3:8.0f} {(cli - parse) * 1e3:10.0f} {py * 1e3:10.1f} {py / (cli - parse):19.2f}")


if __name__ == "__main__":
    main()
