# Estimator objects from Python: the reset of eq. (21), run() against a sample-by-sample loop and
# against `rkse replay` on the same data (identical numbers), argument checking of the arrays.
import json
import re

import numpy as np
import pytest

import rkse
from conftest import SOURCE_DIR, cli, ticks_while

DESIGNS = {
    "sse": lambda: rkse.Sse(rkse.design_kinematic()),
    "rkse": lambda: rkse.Rkse(rkse.design_kinematic()),
    "rkse_paper": lambda: rkse.Rkse(rkse.design_kinematic(discrete_form="paper")),
    "rkse_if_outside": lambda: rkse.Rkse(rkse.design_kinematic(transition_reset="if_outside")),
    "kkf": lambda: rkse.Kkf(rkse.design_kalman()),
    "kkf_bias": lambda: rkse.Kkf(rkse.design_kalman(bias_state=True)),
    "kkf_tv": lambda: rkse.Kkf(rkse.design_kalman(mode="time-varying")),
    "pll": lambda: rkse.Pll(rkse.design_pll()),
    "diff": lambda: rkse.Diff(rkse.design_diff()),
    "rkse_guarded": lambda: rkse.SensorGuard(rkse.Rkse(rkse.design_kinematic()), accel_noise_mps2=0.38),
    "pf": lambda: rkse.Pf(rkse.design_kalman(), particles=200, seed=3),
}


def test_transition_reset_lands_on_the_boundary():
    # eq. (21): one count up from rest, the estimate is reset to the boundary 0.5 (0 + Delta).
    e = rkse.Rkse(rkse.design_kinematic(resolution_um=4.0))
    assert e.init(0, 0.0) == rkse.Status.OK
    st = e.step(1, 0.0)
    assert st & rkse.Status.TRANSITION_RESET and e.status == st
    assert e.y_um == 2.0
    # The SSE does not reset. Paper form: y_q(k) acts over the next interval (zero-order hold),
    # so after one more sample y = Delta + Phi[0, 0] (0 - Delta), the offset decaying by A_e.
    d = rkse.design_kinematic(resolution_um=4.0, discrete_form="paper")
    s = rkse.Sse(d)
    s.init(0, 0.0)
    assert s.step(1, 0.0) == rkse.Status.OK and s.y_um == 0.0
    s.step(1, 0.0)
    assert s.y_um == pytest.approx(4.0 * (1 - d.Phi[0, 0]), rel=1e-12)
    assert s.v_mps == pytest.approx(-4.0 * d.Phi[1, 0], rel=1e-12)
    # Current form: the newest count corrects at once, x = x- + K (y_q - y-) = K Delta from rest.
    d = rkse.design_kinematic(resolution_um=4.0)
    s = rkse.Sse(d)
    s.init(0, 0.0)
    s.step(1, 0.0)
    assert s.y_um == pytest.approx(4.0 * d.K[0], rel=1e-12)


def test_step_reports_the_cores_flags():
    e = rkse.Rkse(rkse.design_kinematic())
    assert e.step(0, 0.0) == rkse.Status.NOT_INITIALIZED
    assert e.step(0, 0.0, h_s=-1.0) == rkse.Status.STEP_REJECTED
    assert e.step(0, 0.0, h_s=1e-4) & rkse.Status.REDISCRETIZED
    assert e.step(3, float("nan")) & rkse.Status.INPUT_REJECTED
    assert e.step(6, 0.0) & rkse.Status.MULTI_LEVEL_JUMP  # 3 cells at once
    assert np.isfinite(e.y_um) and np.isfinite(e.v_mps)


def test_status_flags_are_the_c_apis():
    # include/rkse/rkse.h spells every flag RKSE_STATUS_<NAME> (1u << bit): the same table.
    text = (SOURCE_DIR / "include" / "rkse" / "rkse.h").read_text()
    c = {m[0]: 1 << int(m[1]) for m in re.findall(r"#define RKSE_STATUS_(\w+) \(1u << (\d+)\)", text)}
    assert c and {f.name: int(f.value) for f in rkse.Status if f.value} == c


def loop(est, counts, a_m, t_s=None):
    """run() written out in Python, sample by sample."""
    y, v, st = [], [], []
    for k in range(len(counts)):
        if k == 0:
            s = est.init(int(counts[0]), float(a_m[0]))
        elif t_s is None:
            s = est.step(int(counts[k]), float(a_m[k]))
        else:
            s = est.step(int(counts[k]), float(a_m[k]), float(t_s[k] - t_s[k - 1]))
        y.append(est.y_um)
        v.append(est.v_mps)
        st.append(s)
    return np.array(y), np.array(v), np.array(st, dtype=np.uint32)


@pytest.mark.parametrize("name", sorted(DESIGNS))
@pytest.mark.parametrize("with_t", [False, True])
def test_run_is_the_sample_loop(paper_trace, name, with_t):
    tr = paper_trace
    t = tr["t_s"] if with_t else None
    out = DESIGNS[name]().run(tr["count"], tr["a_m_mps2"], t)
    y, v, st = loop(DESIGNS[name](), tr["count"], tr["a_m_mps2"], t)
    np.testing.assert_array_equal(out["y_hat_um"], y)
    np.testing.assert_array_equal(out["v_hat_mps"], v)
    np.testing.assert_array_equal(out["status"], st)
    assert out["status"].dtype == np.uint32 and out["y_hat_um"].dtype == np.float64


def test_run_continues_where_it_stopped(paper_trace):
    tr = paper_trace
    whole = rkse.Rkse(rkse.design_kinematic()).run(tr["count"], tr["a_m_mps2"], tr["t_s"])
    e = rkse.Rkse(rkse.design_kinematic())
    parts = [e.run(tr["count"][i:j], tr["a_m_mps2"][i:j], tr["t_s"][i:j]) for i, j in [(0, 700), (700, 701), (701, None)]]
    for key in whole:
        np.testing.assert_array_equal(np.concatenate([p[key] for p in parts]), whole[key])


def write_log(path, tr, n=None):
    with open(path, "w") as f:
        f.write("t_s,y_q_um,a_m_mps2\n")
        for t, y, a in zip(tr["t_s"][:n], tr["y_q_um"][:n], tr["a_m_mps2"][:n]):
            f.write(f"{t!r},{y!r},{a!r}\n")


REPLAY_FLAGS = {
    "sse": ["--estimator", "sse"], "rkse": ["--estimator", "rkse"], "kkf": ["--estimator", "kkf"],
    "rkse_paper": ["--estimator", "rkse_paper"],
    "rkse_if_outside": ["--estimator", "rkse", "--transition-reset", "if_outside"],
    "kkf_bias": ["--estimator", "kkf_bias"], "kkf_tv": ["--estimator", "kkf_tv"],
    "pll": ["--estimator", "pll"], "diff": ["--estimator", "diff"],
    "pf": ["--estimator", "pf", "--particles", "200", "--seed", "3"],  # the log starts at rest: the same spread
}


@pytest.mark.parametrize("name", sorted(REPLAY_FLAGS))
def test_run_is_rkse_replay(tmp_path, paper_trace, name):
    # The same log through `rkse replay` and through run(): identical to the last printed digit
    # (the CSV holds shortest round-trip numbers, so equal means bit for bit).
    tr = paper_trace
    write_log(tmp_path / "log.csv", tr)
    # run() starts at rest on the first count, as `rkse replay --initial-v-mps 0` does.
    cli("replay", *REPLAY_FLAGS[name], "--step-s", "5e-05", "--initial-v-mps", "0", "--input", tmp_path / "log.csv",
        "--output", tmp_path / "est.csv")
    ref = np.loadtxt(tmp_path / "est.csv", delimiter=",", skiprows=1)
    out = DESIGNS[name]().run(tr["count"], tr["a_m_mps2"], tr["t_s"])
    np.testing.assert_array_equal(ref[:, 1], out["y_hat_um"])
    np.testing.assert_array_equal(ref[:, 2], out["v_hat_mps"])


@pytest.mark.parametrize("flags", [[], ["--guard-accel-noise-mps2", "0.5", "--guard-glitch-um", "1.5",
                                        "--guard-accel-bias-mps2", "0.01", "--guard-dropout-samples", "40",
                                        "--guard-tracker-hz", "300", "--guard-bias-tau-s", "0.2"]])
def test_guard_is_rkse_replay_guard(tmp_path, paper_trace, flags):
    # rkse.SensorGuard designed from what `rkse replay --guard` was told (the flags; the noise, ADC
    # step and initial errors it took from the log are in its summary): the same configuration
    # and the same estimates, bit for bit.
    tr = paper_trace
    write_log(tmp_path / "log.csv", tr)
    cli("replay", "--estimator", "rkse", "--guard", *flags, "--step-s", "5e-05", "--initial-v-mps", "0",
        "--input", tmp_path / "log.csv", "--output", tmp_path / "est.csv", "--summary", tmp_path / "sum.json")
    ref = np.loadtxt(tmp_path / "est.csv", delimiter=",", skiprows=1)
    d = json.loads((tmp_path / "sum.json").read_text())["guard"]["design"]
    given = {flags[i][len("--guard-"):].replace("-", "_"): float(flags[i + 1]) for i in range(0, len(flags), 2)}
    if "dropout_samples" in given:
        given["dropout_samples"] = int(given["dropout_samples"])
    keywords = {"accel_noise_mps2": d["accel_noise_mps2"], "adc_step_mps2": d["adc_step_mps2"],
                "initial_v_error_mps": d["initial_v_error_mps"], "initial_y_error_um": d["initial_y_error_um"], **given}
    g = rkse.SensorGuard(rkse.Rkse(rkse.design_kinematic()), **keywords)
    assert g.config == d["config"]
    out = g.run(tr["count"], tr["a_m_mps2"], tr["t_s"])
    np.testing.assert_array_equal(ref[:, 1], out["y_hat_um"])
    np.testing.assert_array_equal(ref[:, 2], out["v_hat_mps"])


def test_array_arguments_are_converted_or_refused(paper_trace):
    tr = paper_trace
    c, a, t = tr["count"], tr["a_m_mps2"], tr["t_s"]
    ref = rkse.Rkse(rkse.design_kinematic()).run(c[::2].copy(), a[::2].copy(), t[::2].copy())
    # Non-contiguous views, other integer and float dtypes, lists: converted.
    new = lambda: rkse.Rkse(rkse.design_kinematic())  # noqa: E731
    for args in [(c[::2], a[::2], t[::2]), (c[::2].astype(np.int32), a[::2], t[::2]),
                 (list(c[::2]), list(a[::2]), list(t[::2])), (c[::2].astype(np.int16), a[::2], t[::2])]:
        out = new().run(*args)
        np.testing.assert_array_equal(out["y_hat_um"], ref["y_hat_um"])
    f32 = new().run(c, a.astype(np.float32), t)
    np.testing.assert_array_equal(f32["y_hat_um"], new().run(c, a.astype(np.float32).astype(np.float64), t)["y_hat_um"])
    # Empty arrays: empty results, the object untouched.
    e = new()
    out = e.run(np.array([], dtype=np.int64), np.array([]))
    assert all(v.shape == (0,) for v in out.values()) and e.status == 0
    # Refused, naming the argument.
    with pytest.raises(TypeError, match="^counts: must be an array of integer"):
        new().run(c.astype(float), a)
    with pytest.raises(TypeError, match="^a_m: must be an array of real numbers"):
        new().run(c, a.astype(complex))
    with pytest.raises(TypeError, match="^a_m: "):
        new().run(c, np.array(["x"] * len(c)))
    with pytest.raises(TypeError, match="^counts: "):
        new().run(None, a)
    with pytest.raises(ValueError, match=r"^counts: must be 1-D, got shape \(2, 3\)$"):
        new().run(np.zeros((2, 3), dtype=np.int64), np.zeros(6))
    with pytest.raises(ValueError, match="^a_m: 5 samples, counts has 6$"):
        new().run(np.zeros(6, dtype=np.int64), np.zeros(5))
    with pytest.raises(ValueError, match="^t_s: 5 samples, counts has 6$"):
        new().run(np.zeros(6, dtype=np.int64), np.zeros(6), np.zeros(5))
    with pytest.raises(ValueError, match="^counts: element 1 is beyond the int64 range$"):
        new().run(np.array([0, 2 ** 63], dtype=np.uint64), np.zeros(2))
    with pytest.raises(TypeError):
        new().step(2 ** 63, 0.0)  # not an int64


def test_run_releases_the_gil():
    # While one thread is inside run(), another runs Python code.
    n = 2_000_000
    counts = np.repeat(np.arange(n // 100, dtype=np.int64), 100)
    a_m = np.zeros(n)
    e = rkse.Rkse(rkse.design_kinematic())
    ticks = ticks_while(lambda: e.run(counts, a_m), 5)
    assert ticks > 1000, ticks


def test_guard_holds_back_a_glitch():
    d = rkse.design_kinematic()
    # At rest, the start known: the encoder is checked from the first sample.
    g = rkse.SensorGuard(rkse.Rkse(d), accel_noise_mps2=0.05, initial_v_error_mps=0.0)
    plain = rkse.Rkse(d)
    for est in (g, plain):
        est.init(0, 0.0)
        for _ in range(10):
            est.step(0, 0.0)
    st = g.step(50, 0.0)  # 500 um in one sample: a glitch
    plain.step(50, 0.0)
    assert st & rkse.Status.ENCODER_GLITCH and g.accepted_count == 0
    assert abs(g.y_um) <= 5.0 and plain.y_um > 400
    # Persisting for reanchor_samples (3) samples: taken as real.
    g.step(50, 0.0)
    assert g.step(50, 0.0) & rkse.Status.ENCODER_REANCHORED and g.accepted_count == 50


def test_pf_arguments_and_seed():
    d = rkse.design_kalman()
    p = rkse.Pf(d, particles=64, seed=9)
    assert p.name == "pf" and p.particles == 64
    counts, a_m = np.repeat(np.arange(40, dtype=np.int64), 25), np.zeros(1000)
    same = rkse.Pf(d, particles=64, seed=9).run(counts, a_m)
    other = rkse.Pf(d, particles=64, seed=10).run(counts, a_m)
    np.testing.assert_array_equal(p.run(counts, a_m)["y_hat_um"], same["y_hat_um"])  # deterministic for a seed
    assert not np.array_equal(same["y_hat_um"], other["y_hat_um"])
    with pytest.raises(rkse.DesignError) as err:
        rkse.Pf(d, particles=0)
    assert err.value.parameter == "particles"
    with pytest.raises(rkse.DesignError, match="^initial_v_std_mps: "):
        rkse.Pf(d, initial_v_std_mps=-1.0)
    with pytest.raises(ValueError, match="no bias state"):
        rkse.Pf(rkse.design_kalman(bias_state=True))


def test_guard_arguments():
    e = rkse.Rkse(rkse.design_kinematic())
    # The keywords are rkse replay's --guard-* flags without guard_, named so in the errors.
    for keywords, name in [({"glitch_um": -1.0}, "glitch_um"), ({"dropout_samples": 1}, "dropout_samples"),
                           ({"accel_noise_mps2": -1.0}, "accel_noise_mps2"), ({"tracker_hz": 0.0, "bias_tau_s": 0.1}, "bias_tau_s"),
                           ({"tracker_hz": 1e5}, "tracker_hz"), ({"initial_v_error_mps": float("nan")}, "initial_v_error_mps")]:
        with pytest.raises(rkse.DesignError) as err:
            rkse.SensorGuard(e, **{"accel_noise_mps2": 0.1, **keywords})
        assert err.value.parameter == name
    with pytest.raises(TypeError):
        rkse.SensorGuard(e)  # accel_noise_mps2 is needed
    with pytest.raises(TypeError):
        rkse.SensorGuard(rkse.design_kinematic(), accel_noise_mps2=0.1)
    # The defaults are the replay's: the tracker at 250 Hz, Delta/4 edge allowance, the thresholds
    # of the estimator it guards (Delta = 10 um).
    cfg = rkse.SensorGuard(e, accel_noise_mps2=0.1).config
    assert cfg["encoder_check"] == 1 and cfg["edge_allowance_um"] == 2.5 and cfg["tracker_alpha"] > 0
    assert rkse.SensorGuard(e, accel_noise_mps2=0.1, tracker_hz=0.0).config["tracker_alpha"] == 0
    # The guard copies the estimator: stepping one leaves the other alone.
    g = rkse.SensorGuard(e, accel_noise_mps2=0.1)
    g.init(0, 0.0)
    g.step(1, 0.0)
    assert e.y_um == 0.0 and g.y_um == 5.0
