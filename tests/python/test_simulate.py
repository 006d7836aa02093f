# rkse.simulate and rkse.load_scenario: the trace against the quantizer of eq. (3), paths and
# dicts giving the same run, seeds, and the loader's errors as the command line prints them.
import math

import numpy as np
import pytest

import rkse
from conftest import PAPER, cli_error


def test_trace_obeys_the_quantizer(paper_trace):
    tr = paper_trace
    sc = rkse.load_scenario(PAPER)
    delta = sc["encoder"]["resolution_um"]
    n = len(tr["t_s"])
    assert n == round(sc["loop"]["duration_s"] / sc["loop"]["estimator_period_s"])
    assert tr["count"].dtype == np.int64
    np.testing.assert_array_equal(tr["y_q_um"], tr["count"] * delta)
    # eq. (3): the reading is the cell holding y, |y - y_q| <= Delta / 2.
    assert np.all(np.abs(tr["y_um"] - tr["y_q_um"]) <= delta / 2)
    np.testing.assert_allclose(np.diff(tr["t_s"]), sc["loop"]["estimator_period_s"], rtol=1e-9)
    assert tr["h_s"][0] == pytest.approx(sc["loop"]["estimator_period_s"])
    assert tr["run"]["ok"] and tr["run"]["estimator_samples"] == n
    # The paper's reference y_r = r sin(2 pi f t) + offset.
    ref = sc["reference"]
    np.testing.assert_allclose(tr["y_ref_um"], ref["offset_um"] + ref["amplitude_um"] *
                               np.sin(2 * math.pi * ref["frequency_hz"] * tr["t_s"] + ref["phase_rad"]), atol=1e-9)


def test_dict_path_and_seed_give_the_same_run(paper_trace):
    sc = rkse.load_scenario(PAPER)
    again = rkse.simulate(sc)
    for key, v in paper_trace.items():
        if key != "run":
            np.testing.assert_array_equal(again[key], v, err_msg=key)
    other = rkse.simulate(PAPER, seed=7)
    assert not np.array_equal(other["a_m_mps2"], paper_trace["a_m_mps2"])
    sc["seed"]["value"] = 7
    np.testing.assert_array_equal(rkse.simulate(sc)["a_m_mps2"], other["a_m_mps2"])
    # A dict of a few keys: the rest is the built-in paper setup (paper.toml starts at 23 um).
    short = rkse.simulate({"plant": {"initial_position_um": 23}, "loop": {"duration_s": 0.01}})
    assert len(short["t_s"]) == 200
    np.testing.assert_array_equal(short["a_m_mps2"], paper_trace["a_m_mps2"][:200])


def test_load_scenario_reads_every_key():
    sc = rkse.load_scenario(PAPER)
    assert sc["accelerometer"]["noise_variance_mps2sq"] == 7.3 and sc["loop"]["step_s"] == 1e-6
    assert rkse.load_scenario({"encoder": {"resolution_um": 1}})["encoder"]["resolution_um"] == 1.0
    faulty = rkse.load_scenario({"fault": [{"kind": "encoder_glitch", "start_s": 0.05, "duration_s": 1e-4, "counts": 5}]})
    assert faulty["fault"] == [{"kind": "encoder_glitch", "start_s": 0.05, "duration_s": 1e-4, "counts": 5}]
    tr = rkse.simulate(faulty)
    assert np.any(tr["faults"] != 0)


def test_file_errors_are_the_clis(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[loop]\nduration_s = 0.1\nstep_s = -1\n")
    with pytest.raises(rkse.ScenarioError) as e:
        rkse.load_scenario(bad)
    assert isinstance(e.value, ValueError)
    assert str(e.value) == cli_error("reproduce", "--scenario", bad, "--out", tmp_path / "out", "--quick")
    assert str(e.value) == f"{bad}:3: key 'loop.step_s' = -1: must be > 0"
    assert (e.value.file, e.value.line, e.value.key) == (str(bad), 3, "loop.step_s")
    with pytest.raises(rkse.ScenarioError, match="cannot open scenario file"):
        rkse.simulate(tmp_path / "missing.toml")
    bad.write_text("[loop\n")
    with pytest.raises(rkse.ScenarioError, match=r":1: TOML parse error"):
        rkse.simulate(str(bad))


@pytest.mark.parametrize("scenario,message", [
    ({"loop": {"step_s": -1.0}}, "scenario dict: key 'loop.step_s' = -1: must be > 0"),
    ({"loop": {"bogus": 1}}, "scenario dict: key 'loop.bogus' = 1: unknown key"),
    ({"loop": 5}, "scenario dict: key 'loop' = 5: must be a table [loop]"),
    ({"reference": {"kind": "square"}}, "scenario dict: key 'reference.kind' = \"square\": must be one of"),
    ({"loop": {"step_s": float("nan")}}, "scenario dict: key 'loop.step_s' = nan: must be finite"),
])
def test_dict_errors_name_the_key(scenario, message):
    with pytest.raises(rkse.ScenarioError) as e:
        rkse.simulate(scenario)
    assert str(e.value).startswith(message), str(e.value)
    assert e.value.line is None and e.value.file == "scenario dict"


def test_bad_arguments():
    with pytest.raises(TypeError, match="^scenario dict: key 'loop.step_s': a NoneType is not a scenario value"):
        rkse.simulate({"loop": {"step_s": None}})
    with pytest.raises(TypeError, match="is not a string"):
        rkse.simulate({1: {}})
    with pytest.raises(TypeError, match="^scenario: must be a path"):
        rkse.simulate(42)
    with pytest.raises(ValueError, match=r"^seed: -1 is not in \[0, 2\^64\)"):
        rkse.simulate(PAPER, seed=-1)
    with pytest.raises(TypeError, match="^seed: must be an integer"):
        rkse.simulate(PAPER, seed=1.5)
    np.testing.assert_array_equal(rkse.simulate({"loop": {"duration_s": np.float64(0.001)}, "seed": {"value": np.int64(3)}})["a_m_mps2"],
                                  rkse.simulate({"loop": {"duration_s": 0.001}}, seed=3)["a_m_mps2"])
