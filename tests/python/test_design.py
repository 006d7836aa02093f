# Designs from Python against `rkse design --json` (the same numbers, bit for bit) and against
# closed forms / residuals for the baselines (docs/baselines.md).
import json
import math

import numpy as np
import pytest

import rkse
from conftest import cli, cli_error


def design_json(**kw):
    args = ["design", "--json"]
    for k, v in kw.items():
        args += ["--" + k.replace("_", "-"), repr(v) if isinstance(v, float) else v]
    return json.loads(cli(*args).stdout)


@pytest.mark.parametrize("kw", [
    {},
    {"bandwidth_hz": 55.0, "zeta": 0.9, "resolution_um": 1.0, "step_s": 1e-6, "ky": 1e6},
    {"bandwidth_hz": 12.5, "reset_direction": "balanced", "step_s": 2e-4, "reset_interval_s": 4e-4},
    {"reset_direction": "position", "resolution_um": 20.0, "transition_reset": "if_outside"},
    {"discrete_form": "paper"},
    {"discrete_form": "paper", "reset_direction": "balanced", "bandwidth_hz": 80.0},
])
def test_kinematic_design_is_the_clis(kw):
    d = rkse.design_kinematic(**kw)
    j = design_json(**kw)
    for key in ["L", "P", "H", "Phi", "Gamma"]:
        np.testing.assert_array_equal(getattr(d, key), np.array(j[key]), err_msg=key)
    np.testing.assert_array_equal(d.Ae, np.array(j["Ae"]))
    complex_of = lambda pairs: np.array([complex(re, im) for re, im in pairs])  # noqa: E731
    np.testing.assert_array_equal(d.Ae_eigenvalues, complex_of(j["Ae_eigenvalues"]))
    for key in ["bandwidth_hz", "zeta", "resolution_um", "ky", "step_s", "reset_interval_s"]:
        assert d.spec[key] == j[key], key
    assert d.spec["reset_direction"] == kw.get("reset_direction", "paper")
    form = kw.get("discrete_form", "current")
    # transition_reset not given: the form's default, which the CLI prints for the current form (the
    # paper form prints what it printed before the current form existed, its rule being boundary).
    assert d.spec["discrete_form"] == form
    assert d.spec["transition_reset"] == kw.get("transition_reset", j.get("transition_reset", "boundary"))
    if form == "current":
        assert j["discrete_form"] == "current" and j["transition_reset"] == d.spec["transition_reset"]
        np.testing.assert_array_equal(d.K, np.array(j["K"]))
        np.testing.assert_array_equal(d.Phi_eigenvalues, complex_of(j["Phi_eigenvalues"]))
    else:
        np.testing.assert_array_equal(d.K, [0.0, 0.0])
    assert d.L.shape == (2,) and d.P.shape == (2, 2) and d.Gamma.shape == (2, 2)


@pytest.mark.parametrize("form", ["current", "paper"])
def test_discrete_poles_are_exp_of_the_continuous_ones(form):
    # Both forms place the poles of Phi at exp(lambda(A_e) h).
    d = rkse.design_kinematic(bandwidth_hz=200, step_s=1e-4, discrete_form=form)
    order = lambda z: z.imag  # noqa: E731
    np.testing.assert_allclose(sorted(np.linalg.eigvals(d.Phi), key=order), sorted(np.exp(d.Ae_eigenvalues * 1e-4), key=order),
                               rtol=1e-9)


def test_kinematic_poles_are_eq33():
    # eq. (33): the poles of A_e at 2 pi f_n (-zeta +- j sqrt(1 - zeta^2)).
    d = rkse.design_kinematic(bandwidth_hz=40, zeta=0.5)
    w = 2 * math.pi * 40
    expect = sorted([complex(-0.5 * w, s * w * math.sqrt(0.75)) for s in (-1, 1)], key=lambda z: z.imag)
    got = sorted(d.Ae_eigenvalues, key=lambda z: z.imag)
    np.testing.assert_allclose(got, expect, rtol=1e-12)


def test_design_error_is_the_clis_message():
    # T not a multiple of h: the design layer's DesignError, which the CLI prints after the flag.
    with pytest.raises(rkse.DesignError) as e:
        rkse.design_kinematic(reset_interval_s=7e-5)
    assert isinstance(e.value, ValueError)
    assert e.value.parameter == "reset_interval_s"
    assert "--reset-interval-s: " + str(e.value) == cli_error("design", "--reset-interval-s", "7e-5")


@pytest.mark.parametrize("kw,parameter", [
    ({"bandwidth_hz": -1.0}, "bandwidth_hz"), ({"zeta": 0.0}, "zeta"), ({"step_s": float("nan")}, "step_s"),
    ({"resolution_um": float("inf")}, "resolution_um"), ({"ky": 0.0}, "ky"), ({"reset_interval_s": -1e-3}, "reset_interval_s"),
])
def test_bad_parameters_name_themselves(kw, parameter):
    with pytest.raises(rkse.DesignError) as e:
        rkse.design_kinematic(**kw)
    assert e.value.parameter == parameter and str(e.value).startswith(parameter + ": ")


def test_bad_arguments_raise_value_or_type_errors():
    with pytest.raises(ValueError, match=r"^reset_direction: 'sideways' is not one of paper, balanced, position$"):
        rkse.design_kinematic(reset_direction="sideways")
    with pytest.raises(TypeError):
        rkse.design_kinematic(bandwidth_hz="30")
    with pytest.raises(TypeError):
        rkse.design_kinematic(30.0)  # keyword-only
    with pytest.raises(ValueError, match="^mode: "):
        rkse.design_kalman(mode="steady-state")
    with pytest.raises(ValueError, match="^noise_model: "):
        rkse.design_kalman(noise_model="pink")
    with pytest.raises(rkse.DesignError, match="^discrete_form: = 'tustin': must be current or paper$"):
        rkse.design_kinematic(discrete_form="tustin")
    with pytest.raises(rkse.DesignError) as e:
        rkse.design_kinematic(transition_reset="never")
    assert e.value.parameter == "transition_reset"


def test_pll_gains_are_closed_form():
    d = rkse.design_pll(bandwidth_hz=50, step_s=1e-4)
    w = 2 * math.pi * 50
    assert d.w_rad_s == pytest.approx(w, rel=1e-15)
    assert d.kp_per_s == pytest.approx(2 * w, rel=1e-15)
    assert d.ki_per_s2 == pytest.approx(w * w, rel=1e-15)
    assert d.minus3db_hz == pytest.approx(math.sqrt(3 + math.sqrt(10)) * 50, rel=1e-12)
    # The loop of pll_estimator.hpp over h, in (y, w = k_y v): y' = (1 - a)(y + h w),
    # w' = w - k_i h (y + h w), a = k_p h, b = k_i h^2: z^2 - (2 - a - b) z + (1 - a) = 0.
    h = 1e-4
    a, b = 2 * w * h, w * w * h * h
    poles = np.roots([1, -(2 - a - b), 1 - a])
    order = lambda z: (z.real, z.imag)  # noqa: E731
    np.testing.assert_allclose(sorted(d.eigenvalues, key=order), sorted(poles.astype(complex), key=order), rtol=1e-9)
    assert d.spec == {"bandwidth_hz": 50.0, "resolution_um": 10.0, "step_s": 1e-4, "ky": 1e6}


def test_pll_refuses_an_unstable_bandwidth():
    with pytest.raises(rkse.DesignError) as e:
        rkse.design_pll(bandwidth_hz=2000, step_s=1e-4)  # k_p h = 4 pi f h > 1
    assert e.value.parameter == "bandwidth_hz"


def test_diff_alpha_is_the_low_pass_pole():
    d = rkse.design_diff(cutoff_hz=300, step_s=5e-5)
    assert d.alpha == pytest.approx(math.exp(-2 * math.pi * 300 * 5e-5), rel=1e-15)
    assert d.cutoff_rad_s == pytest.approx(2 * math.pi * 300, rel=1e-15)
    with pytest.raises(rkse.DesignError) as e:
        rkse.design_diff(cutoff_hz=20000, step_s=5e-5)  # above Nyquist
    assert e.value.parameter == "cutoff_hz"


@pytest.mark.parametrize("bias_state", [False, True])
def test_kalman_gain_solves_the_dare(bias_state):
    d = rkse.design_kalman(accel_noise_psd_m2ps3=3.65e-4, bias_state=bias_state, mode="steady")
    n = d.states
    assert n == (3 if bias_state else 2) and d.Phi.shape == (n, n)
    C = np.zeros((1, n))
    C[0, 0] = 1
    P, Phi, Q, R = d.P_prior, d.Phi, d.Q, d.R
    assert R == pytest.approx(10.0 ** 2 / 12, rel=1e-15)
    S = C @ P @ C.T + R
    post = P - P @ C.T @ np.linalg.inv(S) @ C @ P
    residual = Phi @ post @ Phi.T + Q - P
    assert np.max(np.abs(residual)) <= 1e-9 * np.max(np.abs(P))
    np.testing.assert_allclose(d.K, (P @ C.T / S).ravel(), rtol=1e-9)
    np.testing.assert_allclose(d.P_post, post, rtol=1e-9, atol=1e-12 * np.max(np.abs(P)))
    assert np.all(np.abs(d.eigenvalues) < 1)


def test_kalman_held_noise_q_is_closed_form():
    # One noise sample held over h: Q = q_w [[h^3/4, h^2/2], [h^2/2, h]], q_w = k_y^2 q_a.
    q_a, h, ky = 2e-6, 1e-4, 1e6
    d = rkse.design_kalman(accel_noise_psd_m2ps3=q_a, step_s=h, noise_model="held_per_sample")
    q_w = ky * ky * q_a
    np.testing.assert_allclose(d.Q, q_w * np.array([[h ** 3 / 4, h ** 2 / 2], [h ** 2 / 2, h]]), rtol=1e-12)
    assert d.spec["noise_model"] == "held_per_sample" and d.spec["mode"] == "steady"


def test_version_is_the_clis():
    assert "rkse " + rkse.__version__ == cli("--version").stdout.strip()
