"""rkse: reset kinematic state estimation (Zheng & Fu 2009) from Python, on numpy.

The numbers come from the same C++ as the `rkse` command line (the extension rkse._rkse):

  design_kinematic(...)       SSE/RKSE design, as `rkse design --json`
  design_kalman / design_pll / design_diff    the baselines' designs
  Sse, Rkse, Kkf, Pll, Diff   estimators of the real-time core (double), made from a design
  Pf(kalman_design, particles=, seed=)   the particle filter (reference), the same way:
                              .init(count, a_m), .step(count, a_m, h_s=None), .y_um, .v_mps,
                              .status, .run(counts, a_m, t_s=None) over numpy arrays
  SensorGuard(estimator, ...) the same behind the sensor guard
  replay(t_s, y_q_um, a_m_mps2, estimator="rkse", **settings)   `rkse replay` on arrays:
                              estimates, status bits and the --summary dict
  read_log(path, ...)         a log as `rkse replay` reads it, as arrays
  simulate(scenario, seed=None)   a scenario's trace as numpy arrays
  load_scenario(scenario)     every parameter of a scenario (TOML path or dict) as a dict
  Status                      the status flags (enum.IntFlag)

Bad arguments raise ValueError (DesignError, ScenarioError, ConfigError, InputError are
ValueErrors with the command line's message) or TypeError. README.md, "Python", has an example.
"""
import enum as _enum
import tomllib as _tomllib

from . import _rkse
from ._rkse import (
    __version__,
    ConfigError,
    DesignError,
    Diff,
    DiffDesign,
    Estimator,
    InputError,
    KalmanDesign,
    KinematicDesign,
    Kkf,
    Pf,
    Pll,
    PllDesign,
    Rkse,
    ScenarioError,
    SensorGuard,
    Sse,
    design_diff,
    design_kalman,
    design_kinematic,
    design_pll,
    read_log,
    replay,
    simulate,
)

Status = _enum.IntFlag("Status", [("OK", 0)] + [(name.upper(), bit) for name, bit in _rkse.status_flags])
Status.__doc__ = "Status flags of every step (include/rkse/status.hpp); combine with |, test with &."


def load_scenario(scenario):
    """Every parameter of a scenario (TOML file path or dict of sections) as a dict of sections,
    the defaults (the paper's setup) filled in; simulate() accepts it back. Raises ScenarioError
    with the command line's "file:line: key '...' = value: reason" message."""
    return _tomllib.loads(_rkse.scenario_toml(scenario))


__all__ = [n for n in dir() if not n.startswith("_")]
