# rkse.replay against `rkse replay` on the same data: the estimates to the last printed digit (the
# CSV holds shortest round-trip decimals, parsed back they are the exact doubles), the --summary
# JSON key for key, and the same refusals (a setting the estimator does not use, bad values, bad
# samples) as the command line's exit code 2.
import json

import numpy as np
import pytest

import rkse
from conftest import cli, ticks_while

def flags(estimator, settings):
    """The command line's flags for the keyword arguments of rkse.replay."""
    out = ["--estimator", estimator]
    for name, value in settings.items():
        flag = "--" + name.replace("_", "-")
        if value is True:
            out.append(flag)
        else:
            out += [flag, repr(value) if isinstance(value, float) else str(value)]
    return out


def write_log(path, t, y_q, a_m, y_true=None, v_true=None):
    cols = [("t_s", t), ("y_q_um", y_q), ("a_m_mps2", a_m)]
    if y_true is not None:
        cols.append(("y_true_um", y_true))
    if v_true is not None:
        cols.append(("v_true_mps", v_true))
    with open(path, "w") as f:
        f.write(",".join(n for n, _ in cols) + "\n")
        for row in zip(*(c for _, c in cols)):
            f.write(",".join(repr(float(x)) for x in row) + "\n")


def cli_replay(tmp_path, estimator, settings, t, y_q, a_m, y_true=None, v_true=None):
    """`rkse replay` on the arrays: (t, y_hat, v_hat) parsed back exactly, and the summary."""
    write_log(tmp_path / "log.csv", t, y_q, a_m, y_true, v_true)
    cli("replay", *flags(estimator, settings), "--input", tmp_path / "log.csv", "--output", tmp_path / "est.csv",
        "--summary", tmp_path / "sum.json")
    return read_estimates(tmp_path / "est.csv"), json.loads((tmp_path / "sum.json").read_text())


def read_estimates(path):
    """The command line's t_s,y_hat_um,v_hat_mps, each decimal parsed back to its exact double."""
    lines = path.read_text().splitlines()
    assert lines[0] == "t_s,y_hat_um,v_hat_mps"
    return np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]]).reshape(-1, 3)


@pytest.fixture(scope="module")
def moving():
    """A log that starts in motion (3 Hz 2 mm + 40 Hz 100 um, 20 kHz, 10 um cells, accelerometer
    noise 0.38 m/s^2), so the initial velocity is fitted to transitions; with its truth."""
    t = 0.1 + np.arange(4000) * 5e-5
    w1, w2 = 2 * np.pi * 3, 2 * np.pi * 40
    y = 2000 * np.sin(w1 * t) + 100 * np.sin(w2 * t)  # um
    v = (2000 * w1 * np.cos(w1 * t) + 100 * w2 * np.cos(w2 * t)) * 1e-6  # m/s
    a = -(2000 * w1 ** 2 * np.sin(w1 * t) + 100 * w2 ** 2 * np.sin(w2 * t)) * 1e-6
    a_m = a + 0.38 * np.random.default_rng(5).standard_normal(t.size)
    return {"t_s": t, "y_q_um": np.round(y / 10) * 10, "a_m_mps2": a_m, "y_true_um": y, "v_true_mps": v}


CASES = {
    "sse": ("sse", {}),
    "sse_50hz": ("sse", {"bandwidth_hz": 50.0, "zeta": 0.9}),
    "rkse": ("rkse", {}),
    "rkse_paper_form": ("rkse_paper", {}),
    "rkse_current_boundary_balanced": ("rkse", {"transition_reset": "boundary",
                                                "reset_direction": "balanced", "reset_interval_s": 0.001}),
    "kkf": ("kkf", {}),
    "kkf_tv": ("kkf_tv", {"accel_noise_psd": 2e-5}),
    "kkf_bias": ("kkf_bias", {"accel_noise_psd": 2e-5, "bias_walk_psd": 1e-5}),
    "rkse_ct_density": ("rkse_ct", {"accel_noise_density_ug": 400.0, "input_hold": "newest"}),
    "pll": ("pll", {"pll_bandwidth_hz": 300.0}),
    "diff": ("diff", {"diff_cutoff_hz": 400.0}),
    "pf": ("pf", {"particles": 300, "seed": 7}),
    "rkse_bias": ("rkse_bias", {"bias_bandwidth_hz": 5.0, "transition_reset": "boundary"}),
    # The guard's keywords are the --guard-* flags (every one in some case): noise and ADC step
    # estimated from the log unless given.
    "rkse_guard": ("rkse", {"guard": True}),
    "rkse_guard_sensors": ("rkse", {"guard": True, "guard_glitch_um": 2.5, "guard_tracker_hz": 200.0,
                                    "guard_accel_noise_mps2": 0.4, "guard_adc_step_mps2": 0.001}),
    "kkf_guard_bias": ("kkf", {"guard": True, "guard_bias_tau_s": 0.05, "guard_accel_range_mps2": 20.0,
                               "guard_accel_bias_mps2": 0.02}),
    "sse_guard_dropout": ("sse", {"guard": True, "guard_dropout_samples": 30, "guard_tracker_hz": 0.0}),
    "rkse_given_start": ("rkse", {"step_s": 5e-05, "initial_v_mps": 0.01, "initial_y_um": 1234.5, "ky": 1e6}),
    "rkse_ct": ("rkse_ct", {"accel_noise_psd": 3e-6}),
    "rkse_ct_guard": ("rkse_ct", {"guard": True}),
}


@pytest.mark.parametrize("truth", [False, True])
@pytest.mark.parametrize("case", sorted(CASES))
def test_replay_is_rkse_replay(tmp_path, moving, case, truth):
    estimator, settings = CASES[case]
    d = moving
    extra = {"y_true_um": d["y_true_um"], "v_true_mps": d["v_true_mps"]} if truth else {}
    rows, summary = cli_replay(tmp_path, estimator, settings, d["t_s"], d["y_q_um"], d["a_m_mps2"],
                               extra.get("y_true_um"), extra.get("v_true_mps"))
    r = rkse.replay(d["t_s"], d["y_q_um"], d["a_m_mps2"], estimator, **extra, **settings)
    np.testing.assert_array_equal(rows[:, 0], d["t_s"])
    np.testing.assert_array_equal(r["y_hat_um"], rows[:, 1])
    np.testing.assert_array_equal(r["v_hat_mps"], rows[:, 2])
    assert r["summary"] == summary
    assert ("truth" in summary) == truth
    if "initial_v_mps" not in settings:
        assert summary["initial"]["transitions"] >= 2 and summary["initial"]["v_mps"] != 0  # fitted
    # The status bits are the core's: RKSE's resets and the guard's actions are counted from them.
    st = r["status"]
    assert st.dtype == np.uint32 and st.shape == d["t_s"].shape
    count = lambda flag: int(np.count_nonzero(st & flag))  # noqa: E731
    assert count(rkse.Status.TRANSITION_RESET) == summary["transition_resets"]
    assert count(rkse.Status.SATURATION_RESET) == summary["saturation_resets"]
    assert count(rkse.Status.REDISCRETIZED) == summary["off_nominal_periods"]
    assert count(rkse.Status.ENCODER_GLITCH) == summary["guard"]["glitches"]
    # With the guard: designed from the keywords as from the flags (the summary names the inputs).
    if settings.get("guard"):
        design = summary["guard"]["design"]
        for name, key in [("guard_accel_noise_mps2", "accel_noise_mps2"), ("guard_adc_step_mps2", "adc_step_mps2"),
                          ("guard_accel_bias_mps2", "accel_bias_mps2"), ("guard_tracker_hz", "tracker_hz")]:
            if name in settings:
                assert design[key] == settings[name], key
        assert design["accel_noise_source"] == ("option" if "guard_accel_noise_mps2" in settings else "log")
        if "guard_dropout_samples" in settings:
            assert design["config"]["accel_stuck_samples"] == settings["guard_dropout_samples"]
        if "guard_accel_range_mps2" in settings:
            assert design["config"]["accel_range_mps2"] == settings["guard_accel_range_mps2"]


def test_glitches_are_held_back_as_by_the_cli(tmp_path, moving):
    # A log with encoder glitches (+/- 8 cells for one sample): the guard's work is visible and
    # the same on both sides.
    d = moving
    y = d["y_q_um"].copy()
    y[[100, 700, 1300]] += np.array([80.0, -80.0, 80.0])
    settings = {"guard": True}
    rows, summary = cli_replay(tmp_path, "rkse", settings, d["t_s"], y, d["a_m_mps2"])
    r = rkse.replay(d["t_s"], y, d["a_m_mps2"], "rkse", **settings)
    assert summary["guard"]["glitches"] == 3 and r["summary"] == summary
    np.testing.assert_array_equal(r["y_hat_um"], rows[:, 1])
    np.testing.assert_array_equal(r["v_hat_mps"], rows[:, 2])


# A valid value of every estimator setting.
VALUES = {"bandwidth_hz": 40.0, "zeta": 0.8, "reset_interval_s": 0.001, "reset_direction": "balanced",
          "transition_reset": "boundary", "pll_bandwidth_hz": 300.0,
          "diff_cutoff_hz": 500.0, "accel_noise_psd": 1e-05, "accel_noise_density_ug": 300.0, "bias_walk_psd": 1e-5,
          "input_hold": "zoh",
          "particles": 50, "seed": 3, "resolution_um": 10.0, "ky": 1000000.0, "initial_y_um": 20.0,
          "initial_v_mps": 0.01, "bias_bandwidth_hz": 5.0}


@pytest.mark.parametrize("estimator", ["sse", "rkse", "rkse_paper", "kkf", "kkf_bias", "pll", "diff", "pf", "rkse_bias", "rkse_ct"])
def test_settings_are_used_or_refused_as_by_the_cli(tmp_path, moving, estimator):
    # The command line decides which settings an estimator takes; rkse.replay takes the same ones
    # (with the same result) and refuses the others, naming the keyword.
    d = {k: v[:200] for k, v in moving.items()}
    for name, value in VALUES.items():
        p = cli("replay", *flags(estimator, {name: value}), "--input", write_small(tmp_path, d), "--output",
                tmp_path / "est.csv", check=False)
        if p.returncode == 2:
            assert f"--{name.replace('_', '-')}: --estimator {estimator} does not use it" in p.stderr, p.stderr
            with pytest.raises(ValueError, match=f"^{name}: estimator {estimator} does not use it \\(a setting of "):
                rkse.replay(d["t_s"], d["y_q_um"], d["a_m_mps2"], estimator, **{name: value})
        else:
            assert p.returncode == 0, p.stderr
            rows = read_estimates(tmp_path / "est.csv")
            r = rkse.replay(d["t_s"], d["y_q_um"], d["a_m_mps2"], estimator, **{name: value})
            np.testing.assert_array_equal(r["y_hat_um"], rows[:, 1])
            np.testing.assert_array_equal(r["v_hat_mps"], rows[:, 2])


def write_small(tmp_path, d):
    path = tmp_path / "small.csv"
    if not path.exists():
        write_log(path, d["t_s"], d["y_q_um"], d["a_m_mps2"])
    return path


BAD = [  # (estimator, settings, the Python message)
    ("rkse", {"bandwidth_hz": -1.0}, "bandwidth_hz: value -1 must be a finite number > 0"),
    ("rkse", {"bandwidth_hz": 0.0}, "bandwidth_hz: value 0 must be a finite number > 0"),
    ("rkse", {"zeta": float("inf")}, "zeta: value inf must be a finite number"),
    ("rkse", {"reset_interval_s": -0.001}, "reset_interval_s: value -0.001 must be a finite number >= 0"),
    ("rkse_ct", {"input_hold": "cubic"}, "input_hold: value 'cubic' is not one of zoh, foh, newest"),
    ("rkse", {"reset_direction": "sideways"}, "reset_direction: value 'sideways' is not one of paper, balanced, position"),
    ("rkse", {"transition_reset": "never"}, "transition_reset: value 'never' is not one of boundary, if_outside"),
    ("kkf", {"accel_noise_psd": 1e-6, "accel_noise_density_ug": 100.0},
     "accel_noise_density_ug: give it or accel_noise_psd, not both"),
    ("kkf", {"accel_noise_psd": 0.0}, "accel_noise_psd: value 0 must be a finite number > 0"),
    ("pll", {"pll_bandwidth_hz": -5.0}, "pll_bandwidth_hz: value -5 must be a finite number > 0"),
    ("diff", {"diff_cutoff_hz": 0.0}, "diff_cutoff_hz: value 0 must be a finite number > 0"),
    ("pf", {"particles": 0}, r"particles: value 0 not in \[1 - 10000000\]"),
    ("pf", {"particles": 20000000}, r"particles: value 20000000 not in \[1 - 10000000\]"),
    ("pf", {"particles": 50.0}, "particles: value 50 is not an integer"),
    ("pf", {"seed": -1}, "seed: value -1 must be an integer from 0 to 2\\^64 - 1"),
    ("rkse", {"resolution_um": 0.0}, "resolution_um: value 0 must be a finite number > 0"),
    ("rkse", {"ky": -1.0}, "ky: value -1 must be a finite number > 0"),
    ("rkse", {"step_s": 0.0}, "step_s: value 0 must be a finite number > 0"),
    ("rkse", {"step_s": 1e-4}, r"t_s\[0\]: the log's sample period is 5e-05 s \(median of its first 64 intervals\) but "
                               r"step_s is 0.0001 s: they differ by more than 1 %; are the times in seconds\?"),
    ("rkse", {"initial_v_mps": float("nan")}, "initial_v_mps: value nan must be a finite number"),
    ("rkse", {"guard_glitch_um": 20.0}, "guard_glitch_um: needs guard=True"),
    ("rkse", {"guard_accel_noise_mps2": 0.3}, "guard_accel_noise_mps2: needs guard=True"),
    ("rkse", {"guard": True, "guard_glitch_um": -1.0}, "guard_glitch_um: value -1 must be a finite number >= 0"),
    ("rkse", {"guard": True, "guard_accel_noise_mps2": -0.1}, "guard_accel_noise_mps2: value -0.1 must be a finite number >= 0"),
    ("rkse", {"guard": True, "guard_adc_step_mps2": float("nan")}, "guard_adc_step_mps2: value nan must be a finite number"),
    ("rkse", {"guard": True, "guard_accel_bias_mps2": -1.0}, "guard_accel_bias_mps2: value -1 must be a finite number >= 0"),
    ("rkse", {"guard": True, "guard_accel_range_mps2": -1.0}, "guard_accel_range_mps2: value -1 must be a finite number >= 0"),
    ("rkse", {"guard": True, "guard_dropout_samples": 1}, r"guard_dropout_samples: value 1 is not a run \(0: off, or at least 2\)"),
    ("rkse", {"guard": True, "guard_dropout_samples": 2000000}, r"guard_dropout_samples: value 2000000 not in \[0 - 1000000\]"),
    ("rkse", {"guard": True, "guard_dropout_samples": 2.5}, "guard_dropout_samples: value 2.5 is not an integer"),
    ("rkse", {"guard": True, "guard_tracker_hz": -1.0}, "guard_tracker_hz: value -1 must be a finite number >= 0"),
    ("rkse", {"guard": True, "guard_tracker_hz": 20000.0}, "guard_tracker_hz: "),  # the design refuses it
    ("rkse", {"guard": True, "guard_tracker_hz": 0.0, "guard_bias_tau_s": 0.1}, "guard_bias_tau_s: "),  # needs the tracker
    ("rkse", {"resolution_um": 3.0}, r"y_q_um\[0\] = \S+: not a whole number of resolution steps \(3.000000 um\); "
                                     "does resolution_um match the data\\?"),
    ("pll", {"pll_bandwidth_hz": 2000.0}, "pll_bandwidth_hz: "),  # k_p h >= 1: the design refuses it
]


@pytest.mark.parametrize("estimator,settings,message", BAD, ids=[f"{e}-{'-'.join(s)}-{i}" for i, (e, s, _) in enumerate(BAD)])
def test_bad_settings_are_refused_by_both(tmp_path, moving, estimator, settings, message):
    d = {k: v[:200] for k, v in moving.items()}
    p = cli("replay", *flags(estimator, settings), "--input", write_small(tmp_path, d), "--output",
            tmp_path / "est.csv", check=False)
    assert p.returncode == 2, p.stderr
    assert not (tmp_path / "est.csv").exists()
    with pytest.raises(ValueError, match=f"^{message}") as err:
        rkse.replay(d["t_s"], d["y_q_um"], d["a_m_mps2"], estimator, **settings)
    assert "\n" not in str(err.value)


def test_bad_samples_are_named_by_index(tmp_path, moving):
    d = {k: v[:200].copy() for k, v in moving.items()}

    def both(column, k, value, reason):
        bad = {n: d[n].copy() for n in ("t_s", "y_q_um", "a_m_mps2")}
        bad[column][k] = value
        path = tmp_path / f"bad_{column}.csv"
        write_log(path, bad["t_s"], bad["y_q_um"], bad["a_m_mps2"])
        p = cli("replay", "--input", path, "--output", tmp_path / "est.csv", check=False)
        assert p.returncode == 2 and f"{path}:{k + 2}: field '{column}'" in p.stderr and reason in p.stderr, p.stderr
        with pytest.raises(rkse.InputError, match=f"^{column}\\[{k}\\] = .*: {reason}"):
            rkse.replay(bad["t_s"], bad["y_q_um"], bad["a_m_mps2"])

    both("y_q_um", 150, d["y_q_um"][150] + 2.5, "not a whole number of resolution steps")
    both("t_s", 120, d["t_s"][119], r"time does not increase")
    with pytest.raises(rkse.InputError, match=r"^a_m_mps2\[7\] = nan: not a finite number$"):
        a = d["a_m_mps2"].copy()
        a[7] = np.nan
        rkse.replay(d["t_s"], d["y_q_um"], a)
    with pytest.raises(rkse.InputError, match=r"^v_true_mps\[3\] = inf: not a finite number$"):
        v = d["v_true_mps"].copy()
        v[3] = np.inf
        rkse.replay(d["t_s"], d["y_q_um"], d["a_m_mps2"], v_true_mps=v)


def test_array_arguments(tmp_path, moving):
    d = {k: v[:300] for k, v in moving.items()}
    ref = rkse.replay(d["t_s"], d["y_q_um"], d["a_m_mps2"])
    # Non-contiguous views, lists, float32 positions (whole steps of 10 um are exact): converted.
    t2 = np.repeat(d["t_s"], 2)[::2]
    assert not t2.flags.c_contiguous
    for args in [(t2, d["y_q_um"], d["a_m_mps2"]), (list(d["t_s"]), list(d["y_q_um"]), list(d["a_m_mps2"])),
                 (d["t_s"], d["y_q_um"].astype(np.float32), d["a_m_mps2"]),
                 (d["t_s"], d["y_q_um"].astype(np.int64), d["a_m_mps2"])]:
        out = rkse.replay(*args)
        np.testing.assert_array_equal(out["y_hat_um"], ref["y_hat_um"])
        assert out["summary"] == ref["summary"]
    with pytest.raises(ValueError, match="^y_q_um: 299 samples, t_s has 300$"):
        rkse.replay(d["t_s"], d["y_q_um"][1:], d["a_m_mps2"])
    with pytest.raises(ValueError, match="^y_true_um: 2 samples, t_s has 300$"):
        rkse.replay(d["t_s"], d["y_q_um"], d["a_m_mps2"], y_true_um=[0.0, 1.0])
    with pytest.raises(ValueError, match=r"^t_s: must be 1-D, got shape \(2, 150\)$"):
        rkse.replay(d["t_s"].reshape(2, 150), d["y_q_um"], d["a_m_mps2"])
    with pytest.raises(TypeError, match="^a_m_mps2: must be an array of real numbers"):
        rkse.replay(d["t_s"], d["y_q_um"], np.array(["x"] * 300))
    with pytest.raises(TypeError, match="^replay\\(\\) got an unexpected keyword argument 'bandwidth'"):
        rkse.replay(d["t_s"], d["y_q_um"], d["a_m_mps2"], bandwidth=30.0)
    with pytest.raises(TypeError, match="^bandwidth_hz: must be a number, a string or a bool, got list$"):
        rkse.replay(d["t_s"], d["y_q_um"], d["a_m_mps2"], bandwidth_hz=[30.0])
    with pytest.raises(ValueError, match="^bandwidth_hz: value 'fast' is not a number$"):
        rkse.replay(d["t_s"], d["y_q_um"], d["a_m_mps2"], bandwidth_hz="fast")
    replayable = ", ".join(r["name"] for r in rkse.registry() if "replay" in r["surfaces"])
    assert replayable.startswith("sse_paper, sse, rkse_paper, rkse, ") and "bayes" not in replayable
    with pytest.raises(ValueError, match=f"^estimator: 'ekf' is not one of {replayable}$"):
        rkse.replay(d["t_s"], d["y_q_um"], d["a_m_mps2"], "ekf")
    # numpy scalars are their values; 2**64 is out of range.
    out = rkse.replay(d["t_s"], d["y_q_um"], d["a_m_mps2"], "pf", particles=np.int32(40), seed=np.uint64(2 ** 63 + 1))
    assert out["summary"]["settings"]["particles"] == 40 and out["summary"]["settings"]["seed"] == 2 ** 63 + 1
    with pytest.raises(ValueError, match="^seed: value 18446744073709551616 is out of the 64-bit range$"):
        rkse.replay(d["t_s"], d["y_q_um"], d["a_m_mps2"], "pf", seed=2 ** 64)


def test_empty_and_single_sample_logs_are_as_the_cli(tmp_path, moving):
    d = moving
    for n in (0, 1):
        rows, summary = cli_replay(tmp_path, "rkse", {}, d["t_s"][:n], d["y_q_um"][:n], d["a_m_mps2"][:n])
        r = rkse.replay(d["t_s"][:n], d["y_q_um"][:n], d["a_m_mps2"][:n])
        assert r["y_hat_um"].shape == (n,) and r["summary"] == summary
        np.testing.assert_array_equal(r["y_hat_um"], rows[:, 1])


def test_replay_releases_the_gil():
    # While one thread is inside replay(), another runs Python code.
    t = np.arange(1_000_000) * 5e-5
    y = np.round(1000 * np.sin(2 * np.pi * 3 * t) / 10) * 10
    a = -(2 * np.pi * 3) ** 2 * 1e-3 * np.sin(2 * np.pi * 3 * t)
    ticks = ticks_while(lambda: rkse.replay(t, y, a), 3)
    assert ticks > 1000, ticks


def test_read_log_reads_as_rkse_replay_does(tmp_path, moving):
    # A log in ms and mm, with a byte-order mark, CRLF line ends, spaces, an extra column and the
    # columns in another order: read_log gives the samples in s and um, and the replay of those
    # arrays equals `rkse replay` on the file.
    d = {k: v[:500] for k, v in moving.items()}
    path = tmp_path / "drive.csv"
    with open(path, "w", newline="") as f:
        f.write("\ufeffa_m_mps2, t_ms ,note,y_q_mm,v_true_mps\r\n")
        for t, y, a, v in zip(d["t_s"], d["y_q_um"], d["a_m_mps2"], d["v_true_mps"]):
            f.write(f"{a!r}, {t * 1e3!r} ,x,{y / 1e3!r},{v!r}\r\n")
    log = rkse.read_log(path)
    assert sorted(log) == ["a_m_mps2", "bad_rows", "count", "t_s", "v_true_mps", "y_q_um"] and log["bad_rows"] == 0
    np.testing.assert_allclose(log["t_s"], d["t_s"], rtol=1e-15)
    np.testing.assert_array_equal(log["y_q_um"], d["y_q_um"])
    np.testing.assert_array_equal(log["count"], (d["y_q_um"] / 10).astype(np.int64))
    np.testing.assert_array_equal(log["a_m_mps2"], d["a_m_mps2"])
    cli("replay", "--input", path, "--output", tmp_path / "est.csv")
    rows = read_estimates(tmp_path / "est.csv")
    r = rkse.replay(log["t_s"], log["y_q_um"], log["a_m_mps2"], v_true_mps=log["v_true_mps"])
    np.testing.assert_array_equal(r["y_hat_um"], rows[:, 1])
    np.testing.assert_array_equal(r["v_hat_mps"], rows[:, 2])
    # Counts need the resolution; bad rows are named by file and line, or skipped and counted.
    path.write_text("t_s,y_q_counts,a_m_mps2\n0,0,0\n5e-5,1,0\n1e-4,x,0\n1.5e-4,2,0\n")
    with pytest.raises(rkse.InputError, match="^.*drive.csv:1: positions in counts need the encoder resolution"):
        rkse.read_log(path)
    with pytest.raises(rkse.InputError, match="^.*drive.csv:4: field 'y_q_counts' = 'x': not a finite number$"):
        rkse.read_log(path, resolution_um=4.0)
    log = rkse.read_log(path, resolution_um=4.0, skip_bad_rows=True)
    assert log["bad_rows"] == 1 and log["y_q_um"].tolist() == [0.0, 4.0, 8.0] and log["count"].tolist() == [0, 1, 2]
    with pytest.raises(ValueError, match=r"^time_unit: 'min' is not one of s\|ms\|us$"):
        rkse.read_log(path, time_unit="min")
    with pytest.raises(rkse.InputError, match="^path: cannot open '/nonexistent/log.csv'$"):
        rkse.read_log("/nonexistent/log.csv")


def edge_times(d):
    """The time of the latest count change before each sample (linear between the two samples that
    bracket it, as a capture unit would time it to within its clock), NaN before the first."""
    t, y, q = d["t_s"], d["y_true_um"], d["y_q_um"]
    out = np.full(t.size, np.nan)
    last = np.nan
    for k in range(1, t.size):
        if q[k] != q[k - 1]:
            b = q[k] - 5.0 * np.sign(q[k] - q[k - 1])  # the boundary next to the new cell
            last = t[k - 1] + (t[k] - t[k - 1]) * (b - y[k - 1]) / (y[k] - y[k - 1])
        out[k] = last
    return out


@pytest.mark.parametrize("estimator", ["rkse_edge", "rkse_ct_edge"])
def test_edge_times_are_used_as_by_the_cli(tmp_path, moving, estimator):
    d = moving
    te = edge_times(d)
    with open(tmp_path / "log.csv", "w") as f:
        f.write("t_s,y_q_um,a_m_mps2,t_edge_s\n")
        for row in zip(d["t_s"], d["y_q_um"], d["a_m_mps2"], te):
            f.write(",".join(repr(float(x)) for x in row[:3]) + "," + ("" if np.isnan(row[3]) else repr(float(row[3]))) + "\n")
    cli("replay", "--estimator", estimator, "--input", tmp_path / "log.csv", "--output", tmp_path / "est.csv")
    rows = read_estimates(tmp_path / "est.csv")
    r = rkse.replay(d["t_s"], d["y_q_um"], d["a_m_mps2"], estimator, t_edge_s=te)
    np.testing.assert_array_equal(r["y_hat_um"], rows[:, 1])
    np.testing.assert_array_equal(r["v_hat_mps"], rows[:, 2])
    # The edge times are used: without them (the same estimator's plain form) the estimate differs.
    plain = rkse.replay(d["t_s"], d["y_q_um"], d["a_m_mps2"], estimator.replace("_edge", ""))
    assert not np.array_equal(plain["y_hat_um"], r["y_hat_um"])
    with pytest.raises(ValueError, match="the log has no column 't_edge_s'"):
        rkse.replay(d["t_s"], d["y_q_um"], d["a_m_mps2"], estimator)
    with pytest.raises(ValueError, match=r"^t_edge_s: 3 samples, t_s has 4000$"):
        rkse.replay(d["t_s"], d["y_q_um"], d["a_m_mps2"], estimator, t_edge_s=te[:3])
