"""rkse: reset kinematic state estimation (Zheng & Fu 2009) from Python, on numpy.

The numbers come from the same C++ as the `rkse` command line (the extension rkse._rkse):

  design_kinematic(...)       SSE/RKSE design, as `rkse design --json`
  design_kalman / design_pll / design_diff    the baselines' designs
  registry()                  every estimator: name, Python class, settings, surfaces
  Rkse, RksePaper, Sse, RkseCt, RkseEdge, RkseCtEdge, RkseBias, Kkf, KkfTv, KkfBias, Pll, Diff, Pf, ...
                              one class per estimator of the registry (double), made from a
                              design (Rkse(design_kinematic(...))) or from keywords
                              (RkseCt(step_s=1e-4, resolution_um=10, accel_noise_psd=...)):
                              .init(count, a_m), .step(count, a_m, h_s=None), .y_um, .v_mps,
                              .status, .run(counts, a_m, t_s=None) over numpy arrays
  SensorGuard(estimator, ...) the same behind the sensor guard
  replay(t_s, y_q_um, a_m_mps2, estimator="rkse", **settings)   `rkse replay` on arrays:
                              estimates, status bits and the --summary dict
  tune(t_s, y_q_um, a_m_mps2, estimator="rkse", **fixed)   `rkse tune` on arrays: the
                              --json dict (settings, criterion, decided, the accelerometer)
  log_twin(t_s, y_q_um, a_m_mps2, ...)   what rkse tune tunes on: the log's twin, surrogates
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
    DiffDesign,
    Estimator,
    InputError,
    KalmanDesign,
    KinematicDesign,
    PllDesign,
    ScenarioError,
    SensorGuard,
    design_diff,
    design_kalman,
    design_kinematic,
    design_pll,
    log_twin,
    read_log,
    registry,
    replay,
    settings,
    simulate,
    tune,
)

Status = _enum.IntFlag("Status", [("OK", 0)] + [(name.upper(), bit) for name, bit in _rkse.status_flags])
Status.__doc__ = "Status flags of every step (include/rkse/status.hpp); combine with |, test with &."


def _estimator_class(row):
    """The Python class of one registry row: an Estimator made with the row's name."""
    name = row["name"]

    def __init__(self, design=None, **settings):
        Estimator.__init__(self, name, design, **settings)

    keywords = ", ".join(["step_s", "resolution_um", "ky"] + row["settings"])
    doc = (f"{row['what']} (registry row '{name}').\n\n"
           f"{row['python_class']}(design) from a design of its family, or {row['python_class']}(step_s=..., **settings)\n"
           f"with the keywords {keywords} (the flags of `rkse replay --estimator {name}` with '_').")
    return type(row["python_class"], (Estimator,), {"__init__": __init__, "__doc__": doc, "__module__": __name__})


for _row in registry():
    if "python_class" in _row["surfaces"]:
        globals()[_row["python_class"]] = _estimator_class(_row)
del _row


def load_scenario(scenario):
    """Every parameter of a scenario (TOML file path or dict of sections) as a dict of sections,
    the defaults (the paper's setup) filled in; simulate() accepts it back. Raises ScenarioError
    with the command line's "file:line: key '...' = value: reason" message."""
    return _tomllib.loads(_rkse.scenario_toml(scenario))


__all__ = [n for n in dir() if not n.startswith("_")]
