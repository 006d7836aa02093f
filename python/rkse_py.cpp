// The extension module rkse._rkse behind the Python package rkse (python/rkse/__init__.py).
// Thin by design: every number comes from the C++ the command line runs -- rkse::design's
// design_* functions, the core's estimators and sensor guard (driven through estimators::AnyEstimator,
// as `rkse replay` drives them), the scenario loader and the simulator. This file only converts
// arguments and numpy arrays and maps the C++ errors to Python exceptions with the same message.
// Long loops (Estimator.run, simulate) run with the GIL released.
#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <optional>
#include <type_traits>
#include <sstream>
#include <string>
#include <toml++/toml.h>
#include <utility>
#include <vector>

#include "rkse/design/baselines.hpp"
#include "rkse/design/errors.hpp"
#include "rkse/design/guard.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/design/names.hpp"
#include "rkse/io/errors.hpp"
#include "rkse/io/sample_csv.hpp"
#include "rkse/estimators/pf_design.hpp"
#include "rkse/sensor_guard.hpp"
#include "rkse/sim/output.hpp"
#include "rkse/sim/scenario.hpp"
#include "rkse/sim/simulator.hpp"
#include "rkse/status.hpp"
#include "rkse/estimators/registry.hpp"
#include "rkse/tools/replay.hpp"
#include "rkse/tools/tune.hpp"
#include "rkse/version.h"

namespace py = pybind11;
using namespace pybind11::literals;

namespace {

using rkse::Count;
using rkse::Status;
namespace design = rkse::design;
namespace sim = rkse::sim;
using AnyEstimator = rkse::estimators::AnyEstimator<double>;

// ---- exceptions ----------------------------------------------------------------------------
// Subclasses of ValueError carrying what the C++ error knows (.parameter; .file, .line, .key).
// New references kept for the life of the process, as pybind11's register_exception does.
PyObject* g_design_error = nullptr;
PyObject* g_scenario_error = nullptr;
PyObject* g_config_error = nullptr;
PyObject* g_input_error = nullptr;

void raise_with(PyObject* type, const std::string& message, const std::vector<std::pair<const char*, py::object>>& attrs) {
  py::object e = py::reinterpret_borrow<py::object>(type)(message);
  for (const auto& [name, value] : attrs) e.attr(name) = value;
  PyErr_SetObject(type, e.ptr());
}

void translate(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const design::DesignError& e) {
    raise_with(g_design_error, e.what(), {{"parameter", py::str(e.parameter())}});
  } catch (const sim::ScenarioError& e) {
    raise_with(g_scenario_error, e.what(),
               {{"file", py::str(e.file())}, {"line", e.line() > 0 ? py::object(py::int_(e.line())) : py::object(py::none())},
                {"key", py::str(e.key())}});
  } catch (const sim::ConfigError& e) {  // as the CLI prints it: "scenario parameter '...' = ...: ..."
    raise_with(g_config_error, std::string("scenario ") + e.what(), {{"parameter", py::str(e.parameter())}});
  } catch (const rkse::io::InputError& e) {
    raise_with(g_input_error, e.what(), {});
  }
}

// ---- arguments -----------------------------------------------------------------------------
template <class E, std::size_t N>
E choice(const design::NamedChoice<E> (&table)[N], const std::string& parameter, const std::string& name) {
  if (auto v = design::parse_choice(table, name)) return *v;
  throw py::value_error(parameter + ": '" + name + "' is not one of " + design::choice_list(table));
}

// A 1-D numpy array of T, contiguous, from any array-like; kinds lists the accepted dtype kinds
// (numpy's dtype.kind: 'i' signed, 'u' unsigned, 'f' float). Anything else is a TypeError, a
// wrong shape a ValueError, both naming the argument.
template <class T>
py::array_t<T> vector_arg(const py::handle& obj, const char* name, const std::string& kinds, const char* what) {
  py::array a = py::array::ensure(obj);
  if (!a) {
    PyErr_Clear();
    throw py::type_error(std::string(name) + ": must be an array of " + what + ", got " +
                         std::string(py::str(py::type::handle_of(obj).attr("__name__"))));
  }
  const char kind = a.dtype().kind();
  if (kinds.find(kind) == std::string::npos)
    throw py::type_error(std::string(name) + ": must be an array of " + what + ", got dtype " + std::string(py::str(a.dtype())));
  if (a.ndim() != 1) {
    std::string shape;
    for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
    throw py::value_error(std::string(name) + ": must be 1-D, got shape (" + shape + ")");
  }
  auto out = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!out) throw py::error_already_set();
  return out;
}

py::array_t<Count> counts_arg(const py::handle& obj) {
  const py::array a = py::array::ensure(obj);
  PyErr_Clear();
  const bool uint64 = a && a.dtype().kind() == 'u' && a.dtype().itemsize() == 8;
  auto c = vector_arg<Count>(obj, "counts", "iu", "integer encoder counts (y_q / resolution)");
  if (uint64)  // values beyond the int64 range wrapped to negative ones in the cast
    for (py::ssize_t i = 0; i < c.shape(0); ++i)
      if (c.data()[i] < 0) throw py::value_error("counts: element " + std::to_string(i) + " is beyond the int64 range");
  return c;
}

// ---- designs -------------------------------------------------------------------------------
py::array_t<std::complex<double>> complex_array(const std::vector<std::complex<double>>& v) {
  py::array_t<std::complex<double>> a(static_cast<py::ssize_t>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) a.mutable_data()[i] = v[i];
  return a;
}

py::dict spec_dict(const design::KinematicSpec& s) {
  return py::dict("bandwidth_hz"_a = s.bandwidth_hz, "zeta"_a = s.zeta, "resolution_um"_a = s.resolution_um,
                  "step_s"_a = s.step_s, "ky"_a = s.ky, "reset_interval_s"_a = s.reset_interval_s,
                  "reset_direction"_a = design::reset_direction_name(s.direction), "discrete_form"_a = design::form_name(s.form),
                  "transition_reset"_a = design::transition_name(s.transition.value_or(design::default_transition(s.form))));
}
py::dict spec_dict(const design::KalmanSpec& s) {
  return py::dict("accel_noise_psd_m2ps3"_a = s.accel_noise_psd_m2ps3,
                  "noise_model"_a = design::choice_name(design::kAccelNoiseModelNames, s.noise_model),
                  "bias_state"_a = s.bias_state, "bias_walk_psd_m2ps5"_a = s.bias_walk_psd_m2ps5,
                  "resolution_um"_a = s.resolution_um, "step_s"_a = s.step_s, "ky"_a = s.ky,
                  "mode"_a = design::choice_name(design::kKalmanModeNames, s.mode),
                  "initial_v_std_mps"_a = s.initial_v_std_mps, "initial_bias_std_mps2"_a = s.initial_bias_std_mps2);
}
py::dict spec_dict(const design::PllSpec& s) {
  return py::dict("bandwidth_hz"_a = s.bandwidth_hz, "resolution_um"_a = s.resolution_um, "step_s"_a = s.step_s, "ky"_a = s.ky);
}
py::dict spec_dict(const design::DiffSpec& s) {
  return py::dict("cutoff_hz"_a = s.cutoff_hz, "resolution_um"_a = s.resolution_um, "step_s"_a = s.step_s, "ky"_a = s.ky);
}

// ---- estimators ----------------------------------------------------------------------------
// What every Python estimator holds: the C++ step object, the last status, and the time of the
// last sample of a run(..., t_s) so that the next run continues with the right period.
template <class E>
struct Stepper {
  explicit Stepper(E est) : e(std::move(est)) {}
  E e;
  std::uint32_t last = 0;
  bool started = false;
  std::optional<double> last_t;

  std::uint32_t init(Count count, double a_m, double y_offset_um, double v_mps) {
    last = rkse::bits(e.init(count, a_m, y_offset_um, v_mps));
    started = true;
    last_t.reset();
    return last;
  }
  std::uint32_t step(Count count, double a_m, std::optional<double> h_s) {
    last = rkse::bits(h_s ? e.step(count, a_m, *h_s) : e.step(count, a_m));
    started = true;
    last_t.reset();
    return last;
  }
  // Steps over arrays without the GIL (see the docstring in bind_stepper).
  py::dict run(const py::handle& counts_obj, const py::handle& a_m_obj, const py::handle& t_obj) {
    const py::array_t<Count> counts = counts_arg(counts_obj);
    const auto a_m = vector_arg<double>(a_m_obj, "a_m", "iuf", "real numbers (m/s^2)");
    std::optional<py::array_t<double>> t;
    if (!t_obj.is_none()) t = vector_arg<double>(t_obj, "t_s", "iuf", "real numbers (s)");
    const py::ssize_t n = counts.shape(0);
    if (a_m.shape(0) != n)
      throw py::value_error("a_m: " + std::to_string(a_m.shape(0)) + " samples, counts has " + std::to_string(n));
    if (t && t->shape(0) != n)
      throw py::value_error("t_s: " + std::to_string(t->shape(0)) + " samples, counts has " + std::to_string(n));
    py::array_t<double> y(n), v(n);
    py::array_t<std::uint32_t> st(n);
    const Count* c = counts.data();
    const double* a = a_m.data();
    const double* ts = t ? t->data() : nullptr;
    double* yo = y.mutable_data();
    double* vo = v.mutable_data();
    std::uint32_t* so = st.mutable_data();
    {
      py::gil_scoped_release nogil;
      for (py::ssize_t k = 0; k < n; ++k) {
        Status s;
        if (!started) {
          s = e.init(c[k], a[k], 0.0, 0.0);
          started = true;
        } else if (ts && (k > 0 || last_t)) {
          s = e.step(c[k], a[k], ts[k] - (k > 0 ? ts[k - 1] : *last_t));
        } else {
          s = e.step(c[k], a[k]);
        }
        yo[k] = e.y_um();
        vo[k] = static_cast<double>(e.v_mps());
        so[k] = rkse::bits(s);
        last = so[k];
      }
      if (n > 0) {
        if (ts) last_t = ts[n - 1];
        else last_t.reset();
      }
    }
    return py::dict("y_hat_um"_a = y, "v_hat_mps"_a = v, "status"_a = st);
  }
};

using Estimator = Stepper<AnyEstimator>;
using Guard = Stepper<rkse::SensorGuard<AnyEstimator, double>>;
template <class S, class... Extra>
void bind_stepper(py::class_<S, Extra...>& c) {
  c.def("init", &S::init, "count"_a, "a_m"_a, "y_offset_um"_a = 0.0, "v_mps"_a = 0.0,
        "Sets the state from a first sample: encoder count, a_m (m/s^2), the position's offset from\n"
        "count * resolution (um) and the velocity (m/s). Returns the status bits (rkse.Status).")
      .def("step", &S::step, "count"_a, "a_m"_a, "h_s"_a = py::none(),
           "One sample: encoder count and a_m (m/s^2), after the nominal period or after h_s seconds\n"
           "(Phi, Gamma recomputed). Returns the status bits (rkse.Status). A step before init()\n"
           "initialises from its sample (Status.NOT_INITIALIZED).")
      .def("run", &S::run, "counts"_a, "a_m"_a, "t_s"_a = py::none(),
           "Steps over arrays in C++ (GIL released): counts (integers), a_m (m/s^2) and optionally the\n"
           "sample times t_s (s), all of one length. A fresh object is initialised by the first\n"
           "sample (init(counts[0], a_m[0]), as `rkse replay`); with t_s each further sample steps\n"
           "over t_s[k] - t_s[k-1] (the first one over t_s[0] minus the last time of a previous\n"
           "run with t_s), without it at the nominal period. Returns {'y_hat_um', 'v_hat_mps',\n"
           "'status'} (float64, float64, uint32 arrays). Do not use one object from two threads.")
      .def_property_readonly("y_um", [](const S& s) { return s.e.y_um(); }, "Estimated position, um")
      .def_property_readonly("v_mps", [](const S& s) { return static_cast<double>(s.e.v_mps()); }, "Estimated velocity, m/s")
      .def_property_readonly("status", [](const S& s) { return s.last; }, "Status bits of the last init/step/run sample");
}

// An estimator of registry row `name`: from a design made by rkse.design_* (the row the design's
// own, checked against `name`'s family: Rkse(design_kinematic(discrete_form="paper")) is
// rkse_paper), or from keywords: step_s, resolution_um, ky and the row's settings, checked by the
// registry as `rkse replay` checks its flags.
namespace est = rkse::estimators;
rkse::tools::OptionValue option_value(const std::string& name, const py::handle& v);

const est::Kind& family_row(const est::Kind& row, est::Family f, const est::Kind& made) {
  if (row.family != f)
    throw py::type_error(std::string(row.python_class) + ": its design comes from another family (" + made.name + ")");
  return made;
}

Estimator make_estimator(const std::string& name, const py::object& design, const py::kwargs& kw) {
  const est::Kind* row = est::find(name);
  if (!row || !row->on(est::kPythonClass)) throw py::value_error("estimator: '" + name + "' is not one of " + est::names(est::kPythonClass));
  using V = AnyEstimator::Variant;
  if (!design.is_none()) {
    auto none_left = [&](std::initializer_list<const char*> allowed) {
      for (const auto& [k, v] : kw) {
        const std::string key = k.cast<std::string>();
        bool ok = false;
        for (const char* a : allowed) ok = ok || key == a;
        if (!ok) throw py::type_error(std::string(row->python_class) + "(design): unexpected keyword '" + key + "' (the design has the settings)");
      }
    };
    if (py::isinstance<design::KinematicDesign>(design)) {
      none_left({});
      const auto& d = design.cast<const design::KinematicDesign&>();
      const est::Kind& k = family_row(*row, est::Family::kinematic, est::kinematic_kind(d.spec.form, row->mode));
      return Estimator(AnyEstimator(k, V(std::in_place_index<0>, d.coeffs, k.mode)));
    }
    if (py::isinstance<design::KalmanDesign>(design)) {
      const auto& d = design.cast<const design::KalmanDesign&>();
      if (row->family == est::Family::pf) {
        none_left({"particles", "seed", "initial_v_std_mps", "soft_fraction"});
        if (d.spec.bias_state) throw py::value_error("design: the particle filter has no bias state (bias_state=False)");
        const rkse::estimators::PfCoeffs<double> c0;
        const auto particles = kw.contains("particles") ? kw["particles"].cast<std::int64_t>() : c0.particles;
        const auto seed = kw.contains("seed") ? kw["seed"].cast<std::uint64_t>() : c0.seed;
        rkse::estimators::PfCoeffs<double> c = kw.contains("soft_fraction") && !kw["soft_fraction"].is_none()
                                                    ? rkse::estimators::pf_coeffs(d, particles, seed, kw["soft_fraction"].cast<double>())
                                                    : rkse::estimators::pf_coeffs(d, particles, seed);
        if (kw.contains("initial_v_std_mps") && !kw["initial_v_std_mps"].is_none()) {
          const double v = kw["initial_v_std_mps"].cast<double>();
          design::require_positive("initial_v_std_mps", v);
          c.initial_v_std_mps = v;
        }
        return Estimator(AnyEstimator(*row, V(std::in_place_index<5>, c)));
      }
      none_left({});
      const char* made = d.spec.bias_state ? "kkf_bias" : d.spec.mode == rkse::KalmanGainMode::time_varying ? "kkf_tv" : "kkf";
      const est::Kind& k = family_row(*row, est::Family::kalman, est::kind(made));
      if (k.bias_state) return Estimator(AnyEstimator(k, V(std::in_place_index<2>, d.coeffs)));
      return Estimator(AnyEstimator(k, V(std::in_place_index<1>, d.coeffs)));
    }
    if (py::isinstance<design::PllDesign>(design)) {
      none_left({});
      return Estimator(AnyEstimator(family_row(*row, est::Family::pll, est::kind("pll")),
                                    V(std::in_place_index<3>, design.cast<const design::PllDesign&>().coeffs)));
    }
    if (py::isinstance<design::DiffDesign>(design)) {
      none_left({});
      return Estimator(AnyEstimator(family_row(*row, est::Family::diff, est::kind("diff")),
                                    V(std::in_place_index<4>, design.cast<const design::DiffDesign&>().coeffs)));
    }
    throw py::type_error(std::string(row->python_class) + ": design must be a KinematicDesign, KalmanDesign, PllDesign or DiffDesign");
  }
  // From keywords, as the replay takes them.
  est::Scales sc;
  std::vector<std::pair<std::string, est::Value>> values;
  bool have_step = false;
  for (const auto& [k, v] : kw) {
    const std::string key = k.cast<std::string>();
    if (key == "step_s" || key == "resolution_um" || key == "ky") {
      const est::SettingInfo info{key.c_str(), "", est::SettingType::positive, 0, 0, "", nullptr, nullptr, nullptr};
      double x = 0;
      try {
        x = std::get<double>(est::check_setting(info, option_value(key, v), key));
      } catch (const est::SettingError& e) {
        throw rkse::io::InputError(e.what());
      }
      (key == "step_s" ? sc.step_s : key == "resolution_um" ? sc.resolution_um : sc.ky) = x;
      have_step = have_step || key == "step_s";
      continue;
    }
    if (!est::find_setting(key)) {
      std::string list = "step_s, resolution_um, ky";
      for (const std::string& n : row->settings) list += ", " + n;
      throw py::type_error(std::string(row->python_class) + "() got an unexpected keyword argument '" + key + "' (its settings: " + list + ")");
    }
    values.emplace_back(key, option_value(key, v));
  }
  if (!have_step) throw py::type_error(std::string(row->python_class) + "(): step_s (the sample period, s) is required without a design");
  est::Settings st = est::defaults(*row);
  try {
    est::apply_settings(*row, st, values, [](const std::string& n) { return n; }, "estimator");
  } catch (const est::SettingError& e) {
    throw rkse::io::InputError(e.what());
  }
  return Estimator(est::make(*row, st, sc));
}

// ---- scenarios -----------------------------------------------------------------------------
// A Python dict as TOML: tables, arrays (of tables), booleans, integers, floats, strings.
toml::table toml_table(const py::dict& d, const std::string& where);
void toml_value(const py::handle& v, const std::string& key, const std::function<void(toml::node&&)>& put);

std::string key_of(const py::handle& k, const std::string& where) {
  if (!py::isinstance<py::str>(k))
    throw py::type_error("scenario dict: key " + std::string(py::repr(k)) + (where.empty() ? "" : " in '" + where + "'") +
                         " is not a string");
  return k.cast<std::string>();
}

void toml_value(const py::handle& v, const std::string& key, const std::function<void(toml::node&&)>& put) {
  if (py::isinstance<py::bool_>(v)) return put(toml::value<bool>(v.cast<bool>()));
  if (py::isinstance<py::int_>(v)) {
    long long x = 0;
    try {
      x = v.cast<long long>();
    } catch (const py::cast_error&) {
      throw py::value_error("scenario dict: key '" + key + "' = " + std::string(py::str(v)) + ": out of the int64 range");
    }
    return put(toml::value<std::int64_t>(x));
  }
  if (py::isinstance<py::float_>(v)) return put(toml::value<double>(v.cast<double>()));
  if (py::isinstance<py::str>(v)) return put(toml::value<std::string>(v.cast<std::string>()));
  if (py::isinstance<py::dict>(v)) return put(toml_table(v.cast<py::dict>(), key));
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    toml::array arr;
    std::size_t i = 0;
    for (const py::handle& e : v) {
      const std::string k = key + "[" + std::to_string(++i) + "]";
      toml_value(e, k, [&](toml::node&& n) { arr.push_back(std::move(n)); });
    }
    return put(std::move(arr));
  }
  if (py::hasattr(v, "dtype") && py::hasattr(v, "item") && py::getattr(v, "ndim", py::int_(1)).cast<int>() == 0)
    return toml_value(v.attr("item")(), key, put);  // numpy scalar
  throw py::type_error("scenario dict: key '" + key + "': a " + std::string(py::str(py::type::handle_of(v).attr("__name__"))) +
                       " is not a scenario value (bool, int, float, str, dict, list)");
}

toml::table toml_table(const py::dict& d, const std::string& where) {
  toml::table t;
  for (const auto& [k, v] : d) {
    const std::string key = key_of(k, where);
    const std::string dotted = where.empty() ? key : where + "." + key;
    toml_value(v, dotted, [&](toml::node&& n) { t.insert_or_assign(key, std::move(n)); });
  }
  return t;
}

// A scenario from a path (str or os.PathLike) or a dict of sections. The loader validates
// either; for a dict its messages name "scenario dict" and the key, without the line of the
// TOML text the dict was written to.
sim::Scenario scenario_arg(const py::handle& obj) {
  if (py::isinstance<py::dict>(obj)) {
    std::ostringstream text;
    text << toml_table(obj.cast<py::dict>(), "");
    const std::string name = "scenario dict";
    try {
      return sim::load_scenario_string(text.str(), name);
    } catch (const sim::ScenarioError& e) {
      std::string msg = e.what();
      const std::string with_line = name + ":" + std::to_string(e.line()) + ":";
      if (e.line() > 0 && msg.rfind(with_line, 0) == 0) msg = name + ":" + msg.substr(with_line.size());
      throw sim::ScenarioError(msg, name, 0, e.key());
    }
  }
  if (py::isinstance<py::str>(obj) || py::hasattr(obj, "__fspath__")) {
    const std::string path = py::module_::import("os").attr("fspath")(obj).cast<std::string>();
    return sim::load_scenario_file(path);
  }
  throw py::type_error("scenario: must be a path (str, os.PathLike) or a dict of sections, got " +
                       std::string(py::str(py::type::handle_of(obj).attr("__name__"))));
}

py::dict simulate(const py::handle& scenario, const py::object& seed) {
  sim::Scenario s = scenario_arg(scenario);
  if (!seed.is_none()) {
    if (!py::isinstance<py::int_>(seed) || py::isinstance<py::bool_>(seed))
      throw py::type_error("seed: must be an integer, got " + std::string(py::str(py::type::handle_of(seed).attr("__name__"))));
    try {
      s.seed = seed.cast<std::uint64_t>();
    } catch (const py::cast_error&) {
      throw py::value_error("seed: " + std::string(py::str(seed)) + " is not in [0, 2^64)");
    }
  }
  const sim::Simulator simulator(s);
  const auto& columns = sim::trace_columns();
  std::vector<std::vector<double>> real(columns.size());
  std::vector<Count> count;
  std::vector<double> h_s, t_edge;
  std::vector<std::uint32_t> faults;
  sim::RunResult r;
  {
    py::gil_scoped_release nogil;
    const auto n = static_cast<std::size_t>(simulator.total_steps() / simulator.estimator_steps() + 1);
    for (auto& v : real) v.reserve(n);
    r = simulator.run([&](const sim::Sample& smp) {
      for (std::size_t i = 0; i < columns.size(); ++i) {
        if (columns[i].integer) count.push_back(columns[i].integer(smp));
        else real[i].push_back(columns[i].real(smp));
      }
      h_s.push_back(smp.h_s);
      t_edge.push_back(smp.t_edge_s);
      faults.push_back(smp.faults);
    });
  }
  py::dict out;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i].integer) out[columns[i].name] = py::array_t<Count>(static_cast<py::ssize_t>(count.size()), count.data());
    else out[columns[i].name] = py::array_t<double>(static_cast<py::ssize_t>(real[i].size()), real[i].data());
  }
  out["h_s"] = py::array_t<double>(static_cast<py::ssize_t>(h_s.size()), h_s.data());
  out["t_edge_s"] = py::array_t<double>(static_cast<py::ssize_t>(t_edge.size()), t_edge.data());
  out["faults"] = py::array_t<std::uint32_t>(static_cast<py::ssize_t>(faults.size()), faults.data());
  out["run"] = py::dict("completed"_a = r.completed, "travel_limit_exceeded"_a = r.travel_limit_exceeded,
                        "nonfinite_control"_a = r.nonfinite_control, "end_time_s"_a = r.end_time_s, "steps"_a = r.steps,
                        "estimator_samples"_a = r.estimator_samples,
                        "estimator_samples_dropped"_a = r.estimator_samples_dropped,
                        "controller_updates"_a = r.controller_updates, "amplifier_saturations"_a = r.amplifier_saturations,
                        "accel_saturated_samples"_a = r.accel_saturated_samples, "ok"_a = r.ok());
  return out;
}

// ---- replay --------------------------------------------------------------------------------
// A keyword argument of replay() as the replay's options take it.
rkse::tools::OptionValue option_value(const std::string& name, const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (py::isinstance<py::int_>(v)) {
    if (v.cast<py::int_>() >= py::int_(0)) {
      try {
        return v.cast<std::uint64_t>();
      } catch (const py::cast_error&) {
      }
    } else {
      try {
        return v.cast<std::int64_t>();
      } catch (const py::cast_error&) {
      }
    }
    throw py::value_error(name + ": value " + std::string(py::str(v)) + " is out of the 64-bit range");
  }
  if (py::isinstance<py::float_>(v)) return v.cast<double>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::hasattr(v, "dtype") && py::hasattr(v, "item") && py::getattr(v, "ndim", py::int_(1)).cast<int>() == 0)
    return option_value(name, v.attr("item")());  // numpy scalar
  throw py::type_error(name + ": must be a number, a string or a bool, got " +
                       std::string(py::str(py::type::handle_of(v).attr("__name__"))));
}

// The estimates into arrays of the input's length (the source refuses a bad sample, so every
// sample makes a row).
struct ArraySink final : rkse::tools::EstimateSink {
  ArraySink(double* y_out, double* v_out, std::uint32_t* status_out) : y(y_out), v(v_out), st(status_out) {}
  void row(const rkse::io::Sample&, double y_hat, double v_hat, Status s) override {
    y[k] = y_hat;
    v[k] = v_hat;
    st[k] = rkse::bits(s);
    ++k;
  }
  double* y;
  double* v;
  std::uint32_t* st;
  std::size_t k = 0;
};

// A log given as arrays (rkse.replay, rkse.tune): the replay's options from the keywords, the
// arrays (kept alive here) and a source of checked samples over them.
struct ArrayLog {
  rkse::tools::ReplayOptions o;
  py::array_t<double> t, y, a;
  std::optional<py::array_t<double>> y_true, v_true, t_edge;
  rkse::io::SampleArrays::Columns c;
  py::ssize_t n = 0;
  rkse::io::SampleArrays source() const { return rkse::io::SampleArrays(c, o.resolution_um, "resolution_um"); }
};

ArrayLog array_log(const char* function, const py::handle& t_obj, const py::handle& y_obj, const py::handle& a_obj,
                   const std::string& estimator, const py::handle& y_true_obj, const py::handle& v_true_obj,
                   const py::handle& t_edge_obj, const py::kwargs& kwargs) {
  namespace io = rkse::io;
  ArrayLog L;
  L.o.estimator = estimator;
  L.o.keyword_names = true;
  const std::vector<std::string> names = rkse::tools::replay_option_names();
  std::vector<std::pair<std::string, rkse::tools::OptionValue>> values;
  for (const auto& [k, v] : kwargs) {
    const std::string name = k.cast<std::string>();
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      std::string list;
      for (const std::string& nm : names) list += (list.empty() ? "" : ", ") + nm;
      throw py::type_error(std::string(function) + "() got an unexpected keyword argument '" + name + "' (the settings: " + list + ")");
    }
    values.emplace_back(name, option_value(name, v));
  }
  rkse::tools::set_replay_options(L.o, values);
  auto column = [](const py::handle& obj, const std::string& name, const char* unit) {
    return vector_arg<double>(obj, name.c_str(), "iuf", (std::string("real numbers (") + unit + ")").c_str());
  };
  L.t = column(t_obj, io::time_column(io::TimeUnit::s), "s");
  L.y = column(y_obj, io::position_column(io::PositionUnit::um), "um");
  L.a = column(a_obj, io::kAccelColumn, "m/s^2");
  if (!y_true_obj.is_none()) L.y_true = column(y_true_obj, io::truth_column(io::PositionUnit::um), "um");
  if (!v_true_obj.is_none()) L.v_true = column(v_true_obj, io::kTrueVelocityColumn, "m/s");
  if (!t_edge_obj.is_none()) L.t_edge = column(t_edge_obj, io::edge_column(io::TimeUnit::s), "s; NaN: no edge");
  L.n = L.t.shape(0);
  const std::pair<std::string, const py::array_t<double>*> others[] = {
      {io::position_column(io::PositionUnit::um), &L.y}, {io::kAccelColumn, &L.a},
      {io::truth_column(io::PositionUnit::um), L.y_true ? &*L.y_true : nullptr},
      {io::kTrueVelocityColumn, L.v_true ? &*L.v_true : nullptr},
      {io::edge_column(io::TimeUnit::s), L.t_edge ? &*L.t_edge : nullptr}};
  for (const auto& [name, arr] : others)
    if (arr && arr->shape(0) != L.n)
      throw py::value_error(name + ": " + std::to_string(arr->shape(0)) + " samples, t_s has " + std::to_string(L.n));
  L.c.t_s = L.t.data();
  L.c.y_q_um = L.y.data();
  L.c.a_m_mps2 = L.a.data();
  L.c.y_true_um = L.y_true ? L.y_true->data() : nullptr;
  L.c.v_true_mps = L.v_true ? L.v_true->data() : nullptr;
  L.c.t_edge_s = L.t_edge ? L.t_edge->data() : nullptr;
  L.c.size = static_cast<std::size_t>(L.n);
  return L;
}

py::object json_to_python(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

py::dict replay(const py::handle& t_obj, const py::handle& y_obj, const py::handle& a_obj, const std::string& estimator,
                const py::handle& y_true_obj, const py::handle& v_true_obj, const py::handle& t_edge_obj, bool tune_first,
                const py::kwargs& kwargs) {
  ArrayLog L = array_log("replay", t_obj, y_obj, a_obj, estimator, y_true_obj, v_true_obj, t_edge_obj, kwargs);
  if (tune_first) {  // `rkse replay --tune`: the settings rkse tune chooses on these arrays first
    rkse::io::SampleArrays first = L.source();
    rkse::tools::TuneOptions t;
    t.replay = L.o;
    const rkse::tools::TuneResult r = rkse::tools::tune(t, rkse::tools::load_log(L.o, first));
    rkse::tools::apply_tuned(r, L.o);
    nlohmann::json j = rkse::tools::tune_json(r);
    j.erase("grid");
    L.o.tuned = j;
  }
  rkse::io::SampleArrays source = L.source();
  py::array_t<double> y_hat(L.n), v_hat(L.n);
  py::array_t<std::uint32_t> status(L.n);
  ArraySink sink(y_hat.mutable_data(), v_hat.mutable_data(), status.mutable_data());
  rkse::tools::ReplaySummary sum;
  {
    py::gil_scoped_release nogil;
    sum = rkse::tools::replay(L.o, source, sink);
  }
  return py::dict("y_hat_um"_a = y_hat, "v_hat_mps"_a = v_hat, "status"_a = status,
                  "summary"_a = json_to_python(rkse::tools::summary_json(sum, L.o)));
}

// rkse tune on arrays: the same dict as `rkse tune --json`.
py::object tune(const py::handle& t_obj, const py::handle& y_obj, const py::handle& a_obj, const std::string& estimator,
                int points, int surrogates, std::uint64_t tune_seed, bool use_truth, const py::handle& y_true_obj,
                const py::handle& v_true_obj, const py::handle& t_edge_obj, const py::kwargs& kwargs) {
  const ArrayLog L = array_log("tune", t_obj, y_obj, a_obj, estimator, y_true_obj, v_true_obj, t_edge_obj, kwargs);
  rkse::tools::TuneOptions o;
  o.replay = L.o;
  if (points < 2 || points > 1000) throw rkse::io::InputError("points: value " + std::to_string(points) + " not in [2 - 1000]");
  if (surrogates < 1 || surrogates > 100)
    throw rkse::io::InputError("surrogates: value " + std::to_string(surrogates) + " not in [1 - 100]");
  o.points = points;
  o.surrogates = surrogates;
  o.seed = tune_seed;
  o.use_truth = use_truth;
  rkse::io::SampleArrays source = L.source();
  nlohmann::json j;
  {
    py::gil_scoped_release nogil;
    const rkse::tools::LoadedLog log = rkse::tools::load_log(o.replay, source);
    j = rkse::tools::tune_json(rkse::tools::tune(o, log));
  }
  return json_to_python(j);
}

// The twin rkse tune tunes on (log_twin.hpp): its trajectory and accelerometer model, and
// `surrogates` of its surrogate logs.
py::dict log_twin(const py::handle& t_obj, const py::handle& y_obj, const py::handle& a_obj, double resolution_um,
                  int surrogates, std::uint64_t tune_seed) {
  py::dict kw;
  kw["resolution_um"] = resolution_um;
  const ArrayLog L = array_log("log_twin", t_obj, y_obj, a_obj, "rkse", py::none(), py::none(), py::none(), kw);
  rkse::io::SampleArrays source = L.source();
  const rkse::tools::LoadedLog log = rkse::tools::load_log(L.o, source);
  const rkse::tools::LogTwin tw = rkse::tools::identify_twin(log);
  auto arr = [](const std::vector<double>& v) { return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data()); };
  py::list sur;
  for (int i = 0; i < surrogates; ++i) {
    const std::vector<rkse::io::Sample> rows = rkse::tools::surrogate_log(tw, tune_seed, static_cast<std::uint64_t>(i), 0.0);
    std::vector<double> t, y, a, yt, vt, te;
    for (const auto& r : rows) {
      t.push_back(r.t_s);
      y.push_back(r.y_q_um);
      a.push_back(r.a_m_mps2);
      yt.push_back(r.y_true_um);
      vt.push_back(r.v_true_mps);
      te.push_back(r.t_edge_s);
    }
    sur.append(py::dict("t_s"_a = arr(t), "y_q_um"_a = arr(y), "a_m_mps2"_a = arr(a), "y_true_um"_a = arr(yt),
                        "v_true_mps"_a = arr(vt), "t_edge_s"_a = arr(te)));
  }
  const rkse::tools::AccelErrorModel& m = tw.accel;
  return py::dict("t_s"_a = arr(tw.t_s), "y_um"_a = arr(tw.y_um), "v_mps"_a = arr(tw.v_mps), "a_mps2"_a = arr(tw.a_mps2),
                  "accelerometer"_a = py::dict("white_std_mps2"_a = m.white_std_mps2, "adc_step_mps2"_a = m.adc_step_mps2,
                                               "lag_s"_a = m.lag_s, "scale_error"_a = m.scale_error, "bias_mps2"_a = m.bias_mps2,
                                               "seen_band_hz"_a = m.band_hz, "freq_hz"_a = arr(m.freq_hz), "psd"_a = arr(m.psd)),
                  "surrogates"_a = sur);
}

// A log read by rkse replay's reader (the same columns, units and checks) into arrays.
py::dict read_log(const py::handle& path_obj, const std::optional<std::string>& time_unit,
                  const std::optional<std::string>& position_unit, const std::optional<double>& resolution_um,
                  bool skip_bad_rows) {
  namespace io = rkse::io;
  if (!py::isinstance<py::str>(path_obj) && !py::hasattr(path_obj, "__fspath__"))
    throw py::type_error("path: must be a path (str, os.PathLike), got " +
                         std::string(py::str(py::type::handle_of(path_obj).attr("__name__"))));
  const std::string path = py::module_::import("os").attr("fspath")(path_obj).cast<std::string>();
  io::SampleFormat f;
  if (time_unit) {
    f.time_unit = io::parse_time_unit(*time_unit);
    if (!f.time_unit) throw py::value_error("time_unit: '" + *time_unit + "' is not one of " + io::time_unit_choices());
  }
  if (position_unit) {
    f.position_unit = io::parse_position_unit(*position_unit);
    if (!f.position_unit)
      throw py::value_error("position_unit: '" + *position_unit + "' is not one of " + io::position_unit_choices());
  }
  if (resolution_um) design::require_positive("resolution_um", *resolution_um);
  f.resolution_um = resolution_um.value_or(f.resolution_um);
  f.resolution_given = resolution_um.has_value();
  f.skip_bad_rows = skip_bad_rows;
  std::vector<double> t, y, a, yt, vt, te;
  std::vector<Count> count;
  bool has_y_true = false, has_v_true = false, has_edge = false;
  std::uint64_t bad_rows = 0;
  {
    py::gil_scoped_release nogil;
    std::ifstream in(path, std::ios::binary);
    if (!in) throw io::InputError("path: cannot open '" + path + "'");
    io::SampleReader reader(in, path, f);
    has_y_true = reader.has_y_true();
    has_v_true = reader.has_v_true();
    has_edge = reader.has_edge();
    while (auto s = reader.next()) {
      t.push_back(s->t_s);
      y.push_back(s->y_q_um);
      count.push_back(s->count);
      a.push_back(s->a_m_mps2);
      if (has_y_true) yt.push_back(s->y_true_um);
      if (has_v_true) vt.push_back(s->v_true_mps);
      if (has_edge) te.push_back(s->t_edge_s);
    }
    bad_rows = reader.bad_rows();
  }
  auto array = [](const auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    return py::array_t<T>(static_cast<py::ssize_t>(v.size()), v.data());
  };
  py::dict out("t_s"_a = array(t), "y_q_um"_a = array(y), "count"_a = array(count), "a_m_mps2"_a = array(a));
  if (has_y_true) out["y_true_um"] = array(yt);
  if (has_v_true) out["v_true_mps"] = array(vt);
  if (has_edge) out["t_edge_s"] = array(te);
  out["bad_rows"] = bad_rows;
  return out;
}

PyObject* new_error(py::module_& m, const char* name, const char* doc) {
  const std::string full = std::string("rkse.") + name;
  PyObject* t = PyErr_NewExceptionWithDoc(full.c_str(), doc, PyExc_ValueError, nullptr);
  if (!t) throw py::error_already_set();
  m.add_object(name, py::handle(t));  // the module takes its own reference; ours stays
  return t;
}

}  // namespace

PYBIND11_MODULE(_rkse, m) {
  m.doc() = "rkse extension module; use the package: import rkse";
  m.attr("__version__") = RKSE_VERSION_STRING;

  g_design_error = new_error(m, "DesignError", "A design parameter is out of range; .parameter names it (a keyword of the design function).");
  g_scenario_error = new_error(m, "ScenarioError", "A scenario is invalid: 'file:line: key ...'; .file, .line (None if none applies), .key.");
  g_config_error = new_error(m, "ConfigError", "A scenario parameter is out of range or inconsistent; .parameter names it.");
  g_input_error = new_error(m, "InputError", "Bad input data: the message names where and what.");
  py::register_exception_translator(&translate);

  py::list flags;
  for (const auto& f : rkse::kStatusFlagNames) flags.append(py::make_tuple(f.name, rkse::bits(f.flag)));
  m.attr("status_flags") = flags;

  // Designs.
  py::class_<design::KinematicDesign>(m, "KinematicDesign", "SSE/RKSE design (Zheng & Fu 2009, Section V); units um, m/s, s")
      .def_property_readonly("L", [](const design::KinematicDesign& d) -> Eigen::Vector2d { return d.l; }, "Gain L, eq. (33)")
      .def_property_readonly("P", [](const design::KinematicDesign& d) -> Eigen::Matrix2d { return d.p; }, "P of eq. (18)")
      .def_property_readonly("H", [](const design::KinematicDesign& d) -> Eigen::Vector2d { return d.h; }, "Reset direction H, eq. (17)")
      .def_property_readonly("Ae", [](const design::KinematicDesign& d) -> Eigen::Matrix2d { return d.a_e; }, "A_e = A_r - L C_r")
      .def_property_readonly("Ae_eigenvalues", [](const design::KinematicDesign& d) { return complex_array(d.ae_eigenvalues); })
      .def_property_readonly("Phi", [](const design::KinematicDesign& d) -> Eigen::Matrix2d { return d.phi; },
                             "Error dynamics over h: expm(A_e h) (paper form) or (I - K C) Phi_r (current form)")
      .def_property_readonly("Gamma", [](const design::KinematicDesign& d) -> Eigen::Matrix2d { return d.gamma; },
                             "Input matrix, columns (a_m(k-1), y_q): y_q(k-1) in the paper form, y_q(k) in the current form")
      .def_property_readonly("K", [](const design::KinematicDesign& d) -> Eigen::Vector2d { return d.k; },
                             "Correction gain of the current form (zero in the paper form)")
      .def_property_readonly("Phi_eigenvalues", [](const design::KinematicDesign& d) { return complex_array(d.phi_eigenvalues); },
                             "exp(lambda_i h), both forms")
      .def_property_readonly("spec", [](const design::KinematicDesign& d) { return spec_dict(d.spec); });
  const design::KinematicSpec k0;
  m.def(
      "design_kinematic",
      [](double bandwidth_hz, double zeta, double resolution_um, double step_s, double ky, const std::string& direction,
         double reset_interval_s, const std::string& form, const std::optional<std::string>& transition) {
        design::KinematicSpec s;
        s.bandwidth_hz = bandwidth_hz;
        s.zeta = zeta;
        s.resolution_um = resolution_um;
        s.step_s = step_s;
        s.ky = ky;
        s.direction = choice(design::kResetDirectionNames, "reset_direction", direction);
        s.reset_interval_s = reset_interval_s;
        s.form = design::parse_form("discrete_form", form);
        if (transition) s.transition = design::parse_transition("transition_reset", *transition);
        return design::design_kinematic(s);
      },
      py::kw_only(), "bandwidth_hz"_a = k0.bandwidth_hz, "zeta"_a = k0.zeta, "resolution_um"_a = k0.resolution_um,
      "step_s"_a = k0.step_s, "ky"_a = k0.ky, "reset_direction"_a = design::reset_direction_name(k0.direction),
      "reset_interval_s"_a = k0.reset_interval_s, "discrete_form"_a = design::form_name(k0.form),
      "transition_reset"_a = py::none(),
      "The SSE/RKSE design, as `rkse design`: reset_direction paper (eq. 17-18), balanced or position;\n"
      "discrete_form current (predict, then correct with the newest count) or paper (the continuous\n"
      "estimator over each period, count held); transition_reset boundary or if_outside (None: the\n"
      "form's default, design.spec says which).\n"
      "Raises DesignError (a ValueError) naming the parameter.");

  py::class_<design::KalmanDesign>(m, "KalmanDesign", "Kinematic Kalman filter design (kkf); balanced units um, um/s, um/s^2")
      .def_readonly("states", &design::KalmanDesign::states)
      .def_readonly("A", &design::KalmanDesign::a)
      .def_readonly("Phi", &design::KalmanDesign::phi)
      .def_readonly("Gamma", &design::KalmanDesign::gamma)
      .def_readonly("Q", &design::KalmanDesign::q)
      .def_readonly("R", &design::KalmanDesign::r_um2, "Delta^2 / 12, um^2")
      .def_readonly("P_prior", &design::KalmanDesign::p_prior, "DARE solution (a priori covariance)")
      .def_readonly("P_post", &design::KalmanDesign::p_post)
      .def_readonly("K", &design::KalmanDesign::k, "Steady-state gain")
      .def_property_readonly("eigenvalues", [](const design::KalmanDesign& d) { return complex_array(d.eigenvalues); },
                             "of (I - K C) Phi")
      .def_property_readonly("spec", [](const design::KalmanDesign& d) { return spec_dict(d.spec); });
  const design::KalmanSpec q0;
  m.def(
      "design_kalman",
      [](double q_a, const std::string& noise_model, bool bias_state, double q_b, double resolution_um, double step_s, double ky,
         const std::string& mode, double v_std, double b_std) {
        design::KalmanSpec s;
        s.accel_noise_psd_m2ps3 = q_a;
        s.noise_model = choice(design::kAccelNoiseModelNames, "noise_model", noise_model);
        s.bias_state = bias_state;
        s.bias_walk_psd_m2ps5 = q_b;
        s.resolution_um = resolution_um;
        s.step_s = step_s;
        s.ky = ky;
        s.mode = choice(design::kKalmanModeNames, "mode", mode);
        s.initial_v_std_mps = v_std;
        s.initial_bias_std_mps2 = b_std;
        return design::design_kalman(s);
      },
      py::kw_only(), "accel_noise_psd_m2ps3"_a = q0.accel_noise_psd_m2ps3,
      "noise_model"_a = design::choice_name(design::kAccelNoiseModelNames, q0.noise_model), "bias_state"_a = q0.bias_state,
      "bias_walk_psd_m2ps5"_a = q0.bias_walk_psd_m2ps5, "resolution_um"_a = q0.resolution_um, "step_s"_a = q0.step_s,
      "ky"_a = q0.ky, "mode"_a = design::choice_name(design::kKalmanModeNames, q0.mode), "initial_v_std_mps"_a = q0.initial_v_std_mps,
      "initial_bias_std_mps2"_a = q0.initial_bias_std_mps2,
      "The kkf design from the accelerometer noise density q_a ((m/s^2)^2/Hz): DARE gain, Phi, Q.\n"
      "mode steady (DARE gain) or time-varying; noise_model held_per_sample or white.");

  py::class_<design::PllDesign>(m, "PllDesign", "Encoder tracking loop (pll) design")
      .def_readonly("w_rad_s", &design::PllDesign::w_rad_s)
      .def_readonly("kp_per_s", &design::PllDesign::kp_per_s, "2 w")
      .def_readonly("ki_per_s2", &design::PllDesign::ki_per_s2, "w^2")
      .def_readonly("minus3db_hz", &design::PllDesign::minus3db_hz)
      .def_property_readonly("eigenvalues", [](const design::PllDesign& d) { return complex_array(d.eigenvalues); })
      .def_property_readonly("spec", [](const design::PllDesign& d) { return spec_dict(d.spec); });
  const design::PllSpec p0;
  m.def(
      "design_pll",
      [](double bandwidth_hz, double resolution_um, double step_s, double ky) {
        return design::design_pll({bandwidth_hz, resolution_um, step_s, ky});
      },
      py::kw_only(), "bandwidth_hz"_a = p0.bandwidth_hz, "resolution_um"_a = p0.resolution_um, "step_s"_a = p0.step_s,
      "ky"_a = p0.ky, "The pll design: k_p = 2 w, k_i = w^2, w = 2 pi bandwidth_hz.");

  py::class_<design::DiffDesign>(m, "DiffDesign", "Encoder differentiator (diff) design")
      .def_readonly("cutoff_rad_s", &design::DiffDesign::cutoff_rad_s)
      .def_readonly("alpha", &design::DiffDesign::alpha, "exp(-2 pi f_c h)")
      .def_property_readonly("spec", [](const design::DiffDesign& d) { return spec_dict(d.spec); });
  const design::DiffSpec f0;
  m.def(
      "design_diff",
      [](double cutoff_hz, double resolution_um, double step_s, double ky) {
        return design::design_diff({cutoff_hz, resolution_um, step_s, ky});
      },
      py::kw_only(), "cutoff_hz"_a = f0.cutoff_hz, "resolution_um"_a = f0.resolution_um, "step_s"_a = f0.step_s, "ky"_a = f0.ky,
      "The diff design: finite difference through a first-order low-pass of corner cutoff_hz.");

  // Estimators (double core objects): one class, Estimator, made for a registry row; the package
  // (python/rkse/__init__.py) makes one Python class per row on the Python surface from registry().
  py::class_<Estimator> est(m, "Estimator",
                            "An estimator of the registry (double): Estimator(name, design=None, **settings). The package's\n"
                            "classes (rkse.Rkse, rkse.RkseCt, rkse.Kkf, ...; rkse.registry()) call it with their row's name.");
  est.def(py::init(&make_estimator), "estimator"_a, "design"_a = py::none());
  bind_stepper(est);
  est.def_property_readonly("name", [](const Estimator& e) { return std::string(e.e.name()); }, "Its registry row (rkse.registry())")
      .def_property_readonly("particles", [](const Estimator& e) -> py::object {
        if (const auto* p = std::get_if<rkse::estimators::ParticleFilter<double>>(&e.e.variant())) return py::int_(p->coeffs().particles);
        return py::none();
      }, "pf: the number of particles (None for the others)");
  m.def(
      "registry",
      [] {
        py::list rows;
        const std::pair<est::Surface, const char*> surfaces[] = {
            {est::kReplay, "replay"},   {est::kPythonClass, "python_class"}, {est::kCapi, "capi"}, {est::kEmitC, "emit_c"},
            {est::kComparison, "comparison"}, {est::kFaultStudy, "fault_study"}, {est::kBench, "bench"}};
        for (const est::Kind& k : est::kinds()) {
          py::list on;
          for (const auto& [bit, label] : surfaces)
            if (k.on(bit)) on.append(label);
          rows.append(py::dict("name"_a = k.name, "python_class"_a = k.python_class ? py::object(py::str(k.python_class)) : py::none(),
                               "c_name"_a = k.c_name ? py::object(py::str(k.c_name)) : py::none(), "realtime"_a = k.realtime,
                               "edge"_a = k.edge, "settings"_a = k.settings, "tuned"_a = k.tuned, "surfaces"_a = on,
                               "what"_a = k.what));
        }
        return rows;
      },
      "Every estimator of the registry (src/estimators/registry.cpp): name, python_class, c_name, realtime,\n"
      "edge (reads the edge-time column), settings (the keywords it takes), tuned (what rkse.tune chooses),\n"
      "surfaces (where it is offered) and what.");
  m.def(
      "settings",
      [] {
        py::list rows;
        for (const est::SettingInfo& s : est::setting_table())
          rows.append(py::dict("name"_a = s.name, "unit"_a = s.unit, "help"_a = s.help,
                               "alias_of"_a = s.alias_of ? py::object(py::str(s.alias_of)) : py::none()));
        return rows;
      },
      "Every estimator setting of the registry: name (the keyword and JSON key; the flag is --name-with-dashes), unit, help.");

  const design::GuardSpec g0;
  py::class_<Guard> guard(m, "SensorGuard",
                          "An estimator (a copy of the one given) behind rkse::SensorGuard: encoder glitches, lost counts,\n"
                          "stuck encoder, accelerometer saturation, dropout and bias (docs/estimators.md \"Sensor faults\").\n"
                          "Its thresholds are designed (rkse::design::design_guard) for the estimator's resolution, period\n"
                          "and k_y from what it is told of the sensors: the keywords are `rkse replay --guard`'s --guard-*\n"
                          "flags without 'guard_' (accel_noise_mps2 = --guard-accel-noise-mps2, the std of one\n"
                          "accelerometer sample's noise, which the replay estimates from the log; adc_step_mps2,\n"
                          "accel_bias_mps2, accel_range_mps2 (0: off), glitch_um (the encoder's edge allowance, None:\n"
                          "Delta/4), dropout_samples (None: derived; 0: off), tracker_hz (None: 250 Hz, at most a quarter\n"
                          "of the rate; 0: off), bias_tau_s (0: off)), and the bounds of the initial state's errors\n"
                          "initial_v_error_mps and initial_y_error_um (None: the start is unknown, the encoder check\n"
                          "waits for the guard's reference to settle; the replay derives them from its initial-velocity\n"
                          "fit). `config` is the designed GuardConfig.");
  guard.def(py::init([](const Estimator& e, double noise, double adc, double bias, double range, const std::optional<double>& glitch,
                        const std::optional<int>& dropout, const std::optional<double>& tracker_hz, double bias_tau_s,
                        const std::optional<double>& v_error, const std::optional<double>& y_error) {
              design::GuardSpec g;
              g.accel_noise_mps2 = noise;
              g.adc_step_mps2 = adc;
              g.accel_bias_mps2 = bias;
              g.accel_range_mps2 = range;
              g.edge_allowance_um = glitch;
              g.accel_stuck_samples = dropout;
              g.tracker_hz = tracker_hz.value_or(rkse::tools::default_tracker_hz(e.e.coeffs().step_s));
              g.bias_tau_s = bias_tau_s;
              g.initial_v_error_mps = v_error;
              g.initial_y_error_um = y_error;
              const design::GuardDesign d = rkse::tools::design_guard_flags(g, e.e.coeffs(), "");
              return Guard(rkse::SensorGuard<AnyEstimator, double>(e.e, d.config));
            }),
            "estimator"_a, py::kw_only(), "accel_noise_mps2"_a, "adc_step_mps2"_a = g0.adc_step_mps2,
            "accel_bias_mps2"_a = g0.accel_bias_mps2, "accel_range_mps2"_a = g0.accel_range_mps2, "glitch_um"_a = py::none(),
            "dropout_samples"_a = py::none(), "tracker_hz"_a = py::none(), "bias_tau_s"_a = g0.bias_tau_s,
            "initial_v_error_mps"_a = py::none(), "initial_y_error_um"_a = py::none());
  bind_stepper(guard);
  guard.def_property_readonly("accepted_count", [](const Guard& g) { return g.e.accepted_count(); },
                              "The count the estimator last used (differs while a glitch is held back)")
      .def_property_readonly("encoder_accel_mps2", [](const Guard& g) { return g.e.encoder_accel_mps2(); })
      .def_property_readonly("accel_bias_mps2", [](const Guard& g) { return g.e.accel_bias_mps2(); })
      .def_property_readonly(
          "config",
          [](const Guard& g) {
            py::dict d;
#define RKSE_GUARD_DICT(name, def, doc) d[#name] = g.e.config().name;
            RKSE_GUARD_CONFIG_FIELDS(RKSE_GUARD_DICT, RKSE_GUARD_DICT)
#undef RKSE_GUARD_DICT
            return d;
          },
          "The designed configuration (the fields of rkse/guard_fields.h), as `rkse replay --summary`'s guard.design.config");

  // Scenarios and the simulator.
  m.def(
      "scenario_toml", [](const py::handle& scenario) { return sim::scenario_to_toml(scenario_arg(scenario)); }, "scenario"_a,
      "Every parameter of a scenario (path or dict) as TOML, defaults filled in; raises ScenarioError.");
  m.def("replay", &replay, "t_s"_a, "y_q_um"_a, "a_m_mps2"_a, "estimator"_a = rkse::tools::ReplayOptions{}.estimator,
        py::kw_only(), "y_true_um"_a = py::none(), "v_true_mps"_a = py::none(), "t_edge_s"_a = py::none(), "tune"_a = false,
        "`rkse replay` on arrays, in C++ with the GIL released: the sample times t_s (s, strictly\n"
        "increasing), the encoder positions y_q_um (um, whole resolution steps) and the measured\n"
        "accelerations a_m_mps2 (m/s^2), optionally the truth y_true_um and v_true_mps and the time of\n"
        "the latest encoder edge t_edge_s (s, NaN: none; rkse_edge, rkse_ct_edge need it). The settings\n"
        "are the command line's flags with '_' (bandwidth_hz=..., pll_bandwidth_hz=..., step_s=...,\n"
        "initial_v_mps=..., guard=True, guard_glitch_um=...; docs/estimators.md \"Replay\"), refused as\n"
        "there: one the estimator does not use is an InputError (a ValueError) naming it. The period\n"
        "is inferred from the times and the initial velocity fitted to the first transitions unless\n"
        "given; tune=True chooses the settings rkse tune would first (`rkse replay --tune`). Returns\n"
        "{'y_hat_um', 'v_hat_mps' (float64), 'status' (uint32, rkse.Status bits),\n"
        "'summary' (the dict of `rkse replay --summary`)}; the estimates equal the command line's\n"
        "output on the same data bit for bit.");
  m.def("tune", &tune, "t_s"_a, "y_q_um"_a, "a_m_mps2"_a, "estimator"_a = rkse::tools::ReplayOptions{}.estimator, py::kw_only(),
        "points"_a = rkse::tools::TuneOptions{}.points, "surrogates"_a = rkse::tools::TuneOptions{}.surrogates,
        "tune_seed"_a = rkse::tools::TuneOptions{}.seed, "use_truth"_a = true, "y_true_um"_a = py::none(),
        "v_true_mps"_a = py::none(), "t_edge_s"_a = py::none(),
        "`rkse tune` on arrays (docs/estimators.md \"Tuning\"): the estimator's settings chosen on surrogates of\n"
        "the log (or on its truth y_true_um when given and use_truth); a setting given as a keyword (the\n"
        "replay's, bandwidth_hz=...) is held fixed. Returns the dict of `rkse tune --json`, equal to it\n"
        "on the same data: estimator, setting, criterion, score, decided, reason, accelerometer, grid.");
  m.def("log_twin", &log_twin, "t_s"_a, "y_q_um"_a, "a_m_mps2"_a, py::kw_only(), "resolution_um"_a = 10.0,
        "surrogates"_a = 1, "tune_seed"_a = rkse::tools::TuneOptions{}.seed,
        "What rkse tune tunes on: the log's twin (its smoothed trajectory t_s, y_um, v_mps, a_mps2 and the\n"
        "accelerometer model identified from the log) and `surrogates` of its surrogate logs (dicts of\n"
        "t_s, y_q_um, a_m_mps2 and their truth y_true_um, v_true_mps, t_edge_s).");
  m.def("read_log", &read_log, "path"_a, py::kw_only(), "time_unit"_a = py::none(), "position_unit"_a = py::none(),
        "resolution_um"_a = py::none(), "skip_bad_rows"_a = false,
        "A log as `rkse replay` reads it (the same reader: columns by name in any order, units from\n"
        "the names or time_unit s|ms|us and position_unit um|mm|counts, counts need resolution_um;\n"
        "docs/estimators.md \"Replay\"), GIL released. Returns {'t_s' (s), 'y_q_um' (um), 'count'\n"
        "(int64), 'a_m_mps2', and 'y_true_um', 'v_true_mps', 't_edge_s' when the log has them, 'bad_rows'}. A bad\n"
        "row raises InputError 'FILE:LINE: field ...' unless skip_bad_rows (then counted).");
  m.def("simulate", &simulate, "scenario"_a, "seed"_a = py::none(),
        "Runs a scenario (TOML path or dict of sections, as rkse.load_scenario returns) with its own\n"
        "controller and returns its trace at the estimator samples as numpy arrays: t_s, y_um, v_mps,\n"
        "a_mps2, count (int64), y_q_um, a_m_mps2, u_v, d_n, y_ref_um, h_s (period since the previous\n"
        "sample), t_edge_s (the latest edge capture, NaN without encoder.edge_capture or before the first;\n"
        "its age t_s - t_edge_s is what the edge estimators take), faults (uint32 fault bits), and 'run' (a\n"
        "dict: completed, ok, ...). seed replaces the scenario's [seed] value. The GIL is released while it\n"
        "runs.");
}
