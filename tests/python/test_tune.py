"""rkse.tune on arrays against `rkse tune --json` on the same data (equal to the last digit), the
setting it chooses against the truth, held settings, the datasheet density, and errors."""
import json

import numpy as np
import pytest

import rkse
from conftest import SOURCE_DIR, cli

LOG = SOURCE_DIR / "scenarios" / "validation" / "coloured_walk_scale2pct_p2p_10k.toml"


@pytest.fixture(scope="module")
def log():
    tr = rkse.simulate(LOG, seed=2)
    return tr


def write_csv(path, tr, edges=False):
    with open(path, "w") as f:
        f.write("t_s,y_q_um,a_m_mps2" + (",t_edge_s" if edges else "") + "\n")
        for k in range(len(tr["t_s"])):
            row = f"{tr['t_s'][k]!r},{tr['y_q_um'][k]!r},{tr['a_m_mps2'][k]!r}"
            if edges:
                te = tr["t_edge_s"][k]
                row += "," + ("" if np.isnan(te) else repr(te))
            f.write(row + "\n")


@pytest.mark.parametrize("estimator,fixed", [("rkse", {}), ("kkf", {}), ("rkse_bias", {"bandwidth_hz": 40.0}),
                                             ("rkse_ct_edge", {"input_hold": "newest"}), ("diff", {})])
def test_tune_equals_the_command_line(tmp_path, log, estimator, fixed):
    edges = estimator.endswith("_edge")
    write_csv(tmp_path / "log.csv", log, edges)
    flags = []
    for k, v in fixed.items():
        flags += ["--" + k.replace("_", "-"), str(v)]
    p = cli("tune", "--estimator", estimator, "--json", "--input", tmp_path / "log.csv", *flags)
    want = json.loads(p.stdout)
    kw = {"t_edge_s": log["t_edge_s"]} if edges else {}
    got = rkse.tune(log["t_s"], log["y_q_um"], log["a_m_mps2"], estimator, **kw, **fixed)
    assert got == want
    for name in fixed:
        assert name not in got["setting"]  # held fixed: not tuned


def test_the_choice_is_close_to_the_best_against_the_truth(log):
    t, y, a, truth = log["t_s"], log["y_q_um"], log["a_m_mps2"], log["y_um"]
    k0 = len(t) // 5

    def rms(bw):
        r = rkse.replay(t, y, a, "rkse", bandwidth_hz=bw)
        return float(np.sqrt(np.mean((r["y_hat_um"][k0:] - truth[k0:]) ** 2)))

    j = rkse.tune(t, y, a, "rkse")
    best = min(rms(bw) for bw in np.geomspace(1, 1000, 60))
    assert j["decided"] and j["reason"] is None
    assert rms(j["setting"]["bandwidth_hz"]) <= 1.1 * best
    encoder = float(np.sqrt(np.mean((y[k0:] - truth[k0:]) ** 2)))
    assert rms(j["setting"]["bandwidth_hz"]) < encoder  # below the raw encoder
    # The accelerometer it found: the sensor's 2 % scale error and its 100 Hz 2nd-order filter's
    # group delay (sqrt 2 / (2 pi 100) s) within the identification's resolution.
    assert abs(j["accelerometer"]["scale_error"] - 0.02) < 0.01
    assert 1.5e-3 < j["accelerometer"]["lag_s"] < 3e-3


def test_datasheet_density_and_errors(log):
    t, y, a = log["t_s"], log["y_q_um"], log["a_m_mps2"]
    # ug/sqrt(Hz) as a datasheet prints it is q_a = (n 9.80665e-6)^2 / 2.
    r1 = rkse.replay(t, y, a, "kkf", accel_noise_density_ug=400.0)
    amp = 400 * 1e-6 * 9.80665  # the conversion's own order of operations (bit for bit)
    r2 = rkse.replay(t, y, a, "kkf", accel_noise_psd=0.5 * amp * amp)
    np.testing.assert_array_equal(r1["y_hat_um"], r2["y_hat_um"])
    assert r1["summary"]["settings"]["accel_noise_psd"] == pytest.approx((400 * 9.80665e-6) ** 2 / 2, rel=1e-15)
    with pytest.raises(rkse.InputError, match="^estimator: 'pf' is not one rkse tune sets"):
        rkse.tune(t, y, a, "pf")
    with pytest.raises(rkse.InputError, match="^bandwidth_hz: every setting rkse tune chooses for rkse is given"):
        rkse.tune(t, y, a, "rkse", bandwidth_hz=30.0)
    with pytest.raises(rkse.InputError, match=r"^points: value 1 not in \[2 - 1000\]"):
        rkse.tune(t, y, a, "rkse", points=1)
    with pytest.raises(TypeError, match="tune\\(\\) got an unexpected keyword argument 'bandwidth'"):
        rkse.tune(t, y, a, "rkse", bandwidth=3.0)


def test_replay_says_where_its_settings_come_from(tmp_path, log):
    # Defaults: said, with the warning naming rkse tune; --tune: the tuned settings, as rkse.tune
    # chooses them, and the same estimates from Python and the command line.
    write_csv(tmp_path / "log.csv", log)
    t, y, a = log["t_s"], log["y_q_um"], log["a_m_mps2"]
    d = rkse.replay(t, y, a, "rkse")["summary"]
    assert d["setting_source"] == "default" and "rkse tune" in d["setting_warning"]
    assert rkse.replay(t, y, a, "rkse", bandwidth_hz=50.0)["summary"]["setting_source"] == "given"
    r = rkse.replay(t, y, a, "rkse", tune=True)
    assert r["summary"]["setting_source"] == "tuned" and r["summary"]["setting_warning"] is None
    chosen = rkse.tune(t, y, a, "rkse")["setting"]
    assert r["summary"]["tune"]["setting"] == chosen == {"bandwidth_hz": r["summary"]["settings"]["bandwidth_hz"]}
    cli("replay", "--tune", "--input", tmp_path / "log.csv", "--output", tmp_path / "est.csv", "--summary", tmp_path / "s.json")
    assert json.loads((tmp_path / "s.json").read_text()) == r["summary"]
    est = np.loadtxt(tmp_path / "est.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(est[:, 1], r["y_hat_um"])
    p = cli("replay", "--tune", "--input", "-", "--output", tmp_path / "x.csv", check=False)
    assert p.returncode == 2 and "--tune: needs a file" in p.stderr
