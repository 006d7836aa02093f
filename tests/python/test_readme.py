# README.md's Python block runs as written (from the repository root) and says what it claims:
# the RKSE's position error is below the encoder reading's (the paper's Table III).
import contextlib
import io
import os
import re

import numpy as np

import rkse
from conftest import SOURCE_DIR


def test_readme_python_block():
    text = (SOURCE_DIR / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) == 1
    ns, printed = {}, io.StringIO()
    cwd = os.getcwd()
    os.chdir(SOURCE_DIR)
    try:
        with contextlib.redirect_stdout(printed):
            exec(compile(blocks[0], "README.md", "exec"), ns)
    finally:
        os.chdir(cwd)
    m = re.fullmatch(r"RMS e_y = (\S+) um\n", printed.getvalue())
    assert m, printed.getvalue()
    tr, out = ns["trace"], ns["out"]
    rms = float(m.group(1))
    assert rms == np.sqrt(np.mean((out["y_hat_um"] - tr["y_um"]) ** 2))
    assert rms < np.sqrt(np.mean((tr["y_q_um"] - tr["y_um"]) ** 2))
    assert isinstance(ns["guarded"], rkse.SensorGuard) and ns["st"] == ns["kkf"].status
    rep = ns["rep"]
    assert rep["summary"]["rows"] == len(tr["t_s"]) == len(rep["y_hat_um"])
    assert rep["summary"]["estimator"] == "kkf" and rep["summary"]["settings"]["accel_noise_psd"] == 7.3e-6
