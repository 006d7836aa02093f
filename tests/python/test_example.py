# examples/python/compare_estimators.py runs headless, writes a PNG and prints a table whose
# numbers are the estimators' errors (recomputed here) and in which the RKSE beats the bare
# encoder reading and the SSE, as in the paper's Table III.
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import rkse
from conftest import PAPER, SOURCE_DIR

EXAMPLE = SOURCE_DIR / "examples" / "python" / "compare_estimators.py"


def test_compare_estimators(tmp_path):
    png = tmp_path / "fig.png"
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, str(EXAMPLE), str(PAPER), "--from-s", "0.05", "--out", str(png)],
                       capture_output=True, text=True, env=env, check=True)
    table = {}
    for line in p.stdout.splitlines():
        parts = line.split()
        if len(parts) == 4 and parts[0] in ("sse", "rkse", "kkf", "y_q"):
            table[parts[0]] = [float(x) for x in parts[1:]]
    assert set(table) == {"sse", "rkse", "kkf", "y_q"}, p.stdout
    # The PNG: signature and a non-empty image.
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    assert (width, height) == (800, 600)
    # The RKSE row, recomputed.
    tr = rkse.simulate(PAPER)
    out = rkse.Rkse(rkse.design_kinematic(bandwidth_hz=30, zeta=0.707)).run(tr["count"], tr["a_m_mps2"], tr["t_s"])
    w = tr["t_s"] >= 0.05
    e = (out["y_hat_um"] - tr["y_um"])[w]
    assert table["rkse"][0] == pytest.approx(math.sqrt(np.mean(e * e)), abs=5e-5)
    assert table["rkse"][1] == pytest.approx(np.max(np.abs(e)), abs=5e-5)
    e_q = (tr["y_q_um"] - tr["y_um"])[w]
    assert table["y_q"][0] == pytest.approx(math.sqrt(np.mean(e_q * e_q)), abs=5e-5)
    # The paper's claim (Table III): the RKSE's error is below the encoder's own and the SSE's.
    assert table["rkse"][0] < table["y_q"][0]
    assert table["rkse"][0] < table["sse"][0]
