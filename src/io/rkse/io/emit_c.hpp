// Writes the coefficients of a servo design, or of one real-time estimator, as a C header for the
// C API (include/rkse/rkse.h), so that firmware needs no Eigen and no design math:
// `rkse design --emit-c FILE.h [--float] [--estimator NAME]`.
// Doubles are written with %.17g and floats (rounded once from the double design, as
// rkse::design::to_float does) with %.9g and an f suffix: both round-trip to the same bits.
// The initializers are positional (valid C99 and C++), one field a line, each with its name.
#pragma once
#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <variant>

#include "rkse/bias_estimator.hpp"
#include "rkse/crossing_estimator.hpp"
#include "rkse/design/control.hpp"
#include "rkse/diff_estimator.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/pll_estimator.hpp"
#include "rkse/sensor_guard.hpp"

namespace rkse::io {

namespace detail_emit {

class CWriter {
 public:
  CWriter(std::ostream& out, bool use_float) : out_(out), float_(use_float) {}

  void open(const char* field) {
    indent();
    out_ << "{ /* " << field << " */\n";
    ++depth_;
  }
  void close() {
    --depth_;
    indent();
    out_ << "},\n";
  }
  void scalar(const char* field, double v) {
    indent();
    out_ << literal(v) << ", /* " << field << " */\n";
  }
  void integer(const char* field, long long v, const char* symbol = nullptr) {
    indent();
    if (symbol != nullptr) out_ << symbol;
    else out_ << v;
    out_ << ", /* " << field << " */\n";
  }
  template <std::size_t N>
  void vector(const char* field, const double (&v)[N]) {
    indent();
    out_ << "{";
    for (std::size_t i = 0; i < N; ++i) out_ << (i ? ", " : "") << literal(v[i]);
    out_ << "}, /* " << field << " */\n";
  }
  template <std::size_t R, std::size_t C>
  void matrix(const char* field, const double (&m)[R][C]) {
    indent();
    out_ << "{";
    for (std::size_t i = 0; i < R; ++i) {
      out_ << (i ? ", {" : "{");
      for (std::size_t j = 0; j < C; ++j) out_ << (j ? ", " : "") << literal(m[i][j]);
      out_ << "}";
    }
    out_ << "}, /* " << field << " */\n";
  }
  std::string literal(double v) const {
    if (!std::isfinite(v)) throw std::invalid_argument("emit_c_header: non-finite coefficient " + std::to_string(v));
    char buf[48];
    if (float_) std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(static_cast<float>(v)));
    else std::snprintf(buf, sizeof buf, "%.17g", v);
    std::string s(buf);
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    if (float_) s += "f";
    return s;
  }

 private:
  void indent() {
    for (int i = 0; i < depth_; ++i) out_ << "  ";
  }
  std::ostream& out_;
  bool float_;
  int depth_ = 1;
};

// The C spelling (rkse/estimator_fields.h) of an enumeration field's value.
inline const char* choice_symbol(DiscreteForm f) {
  return f == DiscreteForm::current ? "RKSE_FORM_CURRENT" : "RKSE_FORM_PAPER";
}
inline const char* choice_symbol(TransitionRule t) {
  return t == TransitionRule::if_outside ? "RKSE_TRANSITION_IF_OUTSIDE" : "RKSE_TRANSITION_BOUNDARY";
}
inline const char* choice_symbol(CrossingInput h) {
  return h == CrossingInput::zoh ? "RKSE_INPUT_HOLD_ZOH" : h == CrossingInput::newest ? "RKSE_INPUT_HOLD_NEWEST" : "RKSE_INPUT_HOLD_FOH";
}
inline const char* choice_symbol(KalmanGainMode m) {
  return m == KalmanGainMode::time_varying ? "RKSE_GAIN_TIME_VARYING" : "RKSE_GAIN_STEADY_STATE";
}

// The visitor of visit_fields (rkse/detail/field_list.hpp): one initializer line a field, in the
// list's order. (The IMP's e_im has carried a longer label since the first emitted headers.)
struct FieldWriter {
  CWriter& w;
  static const char* label(const char* field) { return std::string(field) == "e_im" ? "e_im = Phi_im - I" : field; }
  void scalar(const char* field, double v) { w.scalar(field, v); }
  template <std::size_t N>
  void vector(const char* field, const double (&v)[N]) {
    w.vector(field, v);
  }
  template <std::size_t N>
  void matrix(const char* field, const double (&m)[N][N]) {
    w.matrix(label(field), m);
  }
  template <class E>
  void choice(const char* field, E e) {
    w.integer(field, 0, choice_symbol(e));
  }
};

// Every field of a coefficient struct with a field list.
template <class C>
void fields(CWriter& w, const C& c) {
  visit_fields(c, FieldWriter{w});
}

}  // namespace detail_emit

/// Whether `s` is a C identifier (letters, digits, '_', not starting with a digit).
inline bool is_c_identifier(const std::string& s) {
  if (s.empty() || (s[0] >= '0' && s[0] <= '9')) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

namespace detail_emit {

// The macro prefix of a header named `name` (a C identifier; the provenance must not close the
// comment), in upper case.
inline std::string checked_upper(const std::string& name, const std::string& provenance) {
  if (!is_c_identifier(name)) throw std::invalid_argument("emit_c_header: name '" + name + "' is not a C identifier");
  if (provenance.find("*/") != std::string::npos) throw std::invalid_argument("emit_c_header: provenance contains '*/'");
  std::string upper = name;
  for (char& c : upper)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return upper;
}

// The leading comment (what the coefficients are, the provenance, `details`: lines that start
// with " * ", the scalar and the units), the include guard and rkse.h.
inline void begin(std::ostream& out, const std::string& upper, const std::string& what, const std::string& provenance,
                  const std::string& details, bool use_float, const char* units) {
  out << "/* Generated by rkse (rkse::io::emit_c_header); regenerate rather than edit.\n"
      << " * Coefficients of " << what << ", for include/rkse/rkse.h.\n";
  if (!provenance.empty()) out << " * " << provenance << "\n";
  out << details << " * Scalar: " << (use_float ? "float (rounded once from the double design)" : "double")
      << ". Units: " << units << ". */\n";
  out << "#ifndef " << upper << "_H\n#define " << upper << "_H\n\n#include \"rkse/rkse.h\"\n\n";
}

// With `guard`, `static const <p>_guard_config <name>_guard`; then the end of the include guard.
inline void end(std::ostream& out, CWriter& w, const char* p, const std::string& name, const std::string& upper,
                const GuardConfig<double>* guard, const char* guarded) {
  if (guard != nullptr) {
    out << "\n/* The sensor guard of " << guarded
        << " (rkse::design::design_guard; docs/estimators.md \"Sensor faults\"). */\n"
        << "static const " << p << "_guard_config " << name << "_guard = {\n";
#define RKSE_EMIT_GUARD_SCALAR(field, def, doc) w.scalar(#field, guard->field);
#define RKSE_EMIT_GUARD_INTEGER(field, def, doc) w.integer(#field, guard->field);
    RKSE_GUARD_CONFIG_FIELDS(RKSE_EMIT_GUARD_SCALAR, RKSE_EMIT_GUARD_INTEGER)
#undef RKSE_EMIT_GUARD_SCALAR
#undef RKSE_EMIT_GUARD_INTEGER
    out << "};\n";
  }
  out << "\n#endif /* " << upper << "_H */\n";
  if (!out) throw std::runtime_error("emit_c_header: write failed");
}

}  // namespace detail_emit

/// Writes a C header defining `static const rkse_f_servo_coeffs <name>_servo` (use_float) or
/// `rkse_d_servo_coeffs` with the design's coefficients (the estimator's Phi, Gamma, H, L inside
/// .estimator, the DOB's and the IMP controller's), plus <NAME>_STEP_S, <NAME>_ESTIMATOR_RATIO,
/// <NAME>_RESOLUTION_UM and <NAME>_U_LIMIT_V; with `guard`, also `static const
/// rkse_f_guard_config <name>_guard` (rkse::design::design_guard's numbers, the fields of
/// rkse/guard_fields.h) for rkse_f_guard_configure with the servo's estimator. `name` must be a C
/// identifier; `provenance` is put in the leading comment (for example the command line). Throws
/// std::invalid_argument for a bad name or a non-finite coefficient.
inline void emit_c_header(const design::ServoDesign& d, bool use_float, std::ostream& out,
                          const std::string& name = "rkse_design", const std::string& provenance = "",
                          const GuardConfig<double>* guard = nullptr) {
  const std::string upper = detail_emit::checked_upper(name, provenance);
  const ServoCoeffs<double>& c = d.coeffs;
  const design::ServoSpec& s = d.spec;
  const char* p = use_float ? "rkse_f" : "rkse_d";
  detail_emit::CWriter w(out, use_float);

  std::ostringstream details;
  details.precision(out.precision());
  details.flags(out.flags());
  details << " * Experiment " << (s.experiment == design::Experiment::a ? "A: acceleration DOB (8) + RKSE (25)-(28) on a_m"
                                                                           : "B: position DOB (51) + model-based SSE (15) on u_c")
          << " + IMP (48).\n"
          << " * T_s = " << s.step_s << " s, estimator period T_s/" << s.estimator_ratio << ", f_n = "
          << s.estimator.bandwidth_hz << " Hz, zeta = " << s.estimator.zeta << ", Delta = " << s.estimator.resolution_um
          << " um, u_limit = " << s.u_limit_v << " V.\n";
  detail_emit::begin(out, upper, "the composed servo of Zheng & Fu (2009), Fig. 6", provenance, details.str(), use_float,
                     "um, m/s, V, s");
  out << "#define " << upper << "_STEP_S " << w.literal(c.step_s) << "\n";
  out << "#define " << upper << "_ESTIMATOR_RATIO " << c.estimator_ratio << "\n";
  out << "#define " << upper << "_RESOLUTION_UM " << w.literal(c.estimator.delta_um) << "\n";
  out << "#define " << upper << "_U_LIMIT_V " << w.literal(c.imp.u_limit_v) << "\n\n";
  out << "static const " << p << "_servo_coeffs " << name << "_servo = {\n";
  const char* dob = c.dob == DobKind::acceleration ? "RKSE_DOB_ACCELERATION"
                    : c.dob == DobKind::position   ? "RKSE_DOB_POSITION"
                                                   : "RKSE_DOB_NONE";
  w.integer("dob", 0, dob);
  w.open("accel_dob, eq. (8)");
  detail_emit::fields(w, c.accel_dob);
  w.close();
  w.open("position_dob, eq. (51)");
  detail_emit::fields(w, c.position_dob);
  w.close();
  w.open(c.estimator.form == DiscreteForm::current
             ? "estimator (current form): L eq. (33), H eq. (17), Phi = (I - K C) Phi_r, Gamma = (I - K C) Gamma_r, K"
             : "estimator (paper form): L eq. (33), H eq. (17), Phi = expm(A_e h), Gamma = ZOH input column");
  detail_emit::fields(w, c.estimator);  // the field list of rkse/estimator_fields.h, in its order
  w.close();
  w.integer("reset_mode", 0, c.reset_mode == ResetMode::reset ? "RKSE_RESET" : "RKSE_RESET_NONE");
  w.integer("estimator_input", 0,
            c.estimator_input == EstimatorInput::control ? "RKSE_INPUT_CONTROL" : "RKSE_INPUT_ACCELERATION");
  w.open("imp, eq. (48)");
  detail_emit::fields(w, c.imp);
  w.close();
  w.scalar("step_s", c.step_s);
  w.integer("estimator_ratio", c.estimator_ratio);
  w.scalar("encoder_offset_um", c.encoder_offset_um);
  out << "};\n";
  detail_emit::end(out, w, p, name, upper, guard, ".estimator");
}

/// One real-time estimator's coefficients for `rkse design --emit-c --estimator NAME`
/// (docs/target.md): the kinematic estimator with its reset mode (sse, rkse, rkse_paper,
/// rkse_edge), or another estimator's coefficient struct (the kkf with its state count).
struct KinematicCoeffsAndMode {
  EstimatorCoeffs<double> coeffs;
  ResetMode mode = ResetMode::reset;
};
struct KalmanCoeffsAndStates {
  KalmanCoeffs<double> coeffs;
  bool bias_state = false;  // 3 states: rkse_*_kkf_bias
};
struct EstimatorHeader {
  std::string estimator;  // its name, as --estimator
  std::string what;       // one line for the leading comment
  bool edge = false;      // stepped with *_step_edge: the edge time of the latest count change
  std::variant<KinematicCoeffsAndMode, CrossingCoeffs<double>, BiasCoeffs<double>, KalmanCoeffsAndStates,
               PllCoeffs<double>, DiffCoeffs<double>>
      coeffs;
};

namespace detail_emit {

// The C API object an estimator's coefficients configure ("crossing": rkse_f_crossing, configured
// by rkse_f_crossing_configure) and their struct ("crossing_coeffs").
struct CObject {
  const char* object;
  const char* coeffs;
};
inline CObject c_object(const KinematicCoeffsAndMode&) { return {"estimator", "estimator_coeffs"}; }
inline CObject c_object(const CrossingCoeffs<double>&) { return {"crossing", "crossing_coeffs"}; }
inline CObject c_object(const BiasCoeffs<double>&) { return {"bias", "bias_coeffs"}; }
inline CObject c_object(const KalmanCoeffsAndStates& k) { return {k.bias_state ? "kkf_bias" : "kkf", "kalman_coeffs"}; }
inline CObject c_object(const PllCoeffs<double>&) { return {"pll", "pll_coeffs"}; }
inline CObject c_object(const DiffCoeffs<double>&) { return {"diff", "diff_coeffs"}; }
template <class C>
const C& coefficients(const C& c) {
  return c;
}
inline const EstimatorCoeffs<double>& coefficients(const KinematicCoeffsAndMode& k) { return k.coeffs; }
inline const KalmanCoeffs<double>& coefficients(const KalmanCoeffsAndStates& k) { return k.coeffs; }

}  // namespace detail_emit

/// Writes a C header defining `static const rkse_f_<coeffs> <name>_<object>` (use_float) or
/// rkse_d_..., the estimator's coefficients for rkse_f_<object>_configure (object: estimator,
/// crossing, bias, kkf, kkf_bias, pll, diff; the fields of its list in rkse/estimator_fields.h),
/// plus <NAME>_STEP_S, <NAME>_RESOLUTION_UM and, for the kinematic estimator, <NAME>_RESET_MODE
/// (the mode argument of rkse_f_estimator_configure). With `guard` (the kinematic estimator
/// only: the C API guards the SSE/RKSE), also `static const rkse_f_guard_config <name>_guard`.
/// Throws std::invalid_argument for a bad name, a non-finite coefficient or a guard of another
/// estimator.
inline void emit_c_estimator_header(const EstimatorHeader& e, bool use_float, std::ostream& out,
                                    const std::string& name = "rkse_design", const std::string& provenance = "",
                                    const GuardConfig<double>* guard = nullptr) {
  const std::string upper = detail_emit::checked_upper(name, provenance);
  const auto* kinematic = std::get_if<KinematicCoeffsAndMode>(&e.coeffs);
  if (guard != nullptr && (kinematic == nullptr || e.edge))
    throw std::invalid_argument("emit_c_header: the C API guards the SSE/RKSE stepped without edge times, not " + e.estimator);
  const char* p = use_float ? "rkse_f" : "rkse_d";
  detail_emit::CWriter w(out, use_float);
  std::visit(
      [&](const auto& v) {
        const detail_emit::CObject o = detail_emit::c_object(v);
        const auto& c = detail_emit::coefficients(v);
        const std::string object = std::string(p) + "_" + o.object;
        const std::string details = " * Use: " + object + "_configure(&e, &" + name + "_" + o.object +
                                    (kinematic ? ", " + upper + "_RESET_MODE" : std::string()) + "), then every sample " +
                                    object + (e.edge ? "_step_edge(&e, count, a_m, edge_age_s)" : "_step(&e, count, a_m)") +
                                    " (rkse/rkse.h).\n";
        detail_emit::begin(out, upper, "the estimator " + e.estimator + " (" + e.what + ")", provenance, details, use_float,
                           "um, m/s, s");
        out << "#define " << upper << "_STEP_S " << w.literal(c.step_s) << "\n";
        out << "#define " << upper << "_RESOLUTION_UM " << w.literal(c.delta_um) << "\n";
        if (kinematic)
          out << "#define " << upper << "_RESET_MODE " << (kinematic->mode == ResetMode::reset ? "RKSE_RESET" : "RKSE_RESET_NONE")
              << "\n";
        out << "\nstatic const " << p << "_" << o.coeffs << " " << name << "_" << o.object << " = {\n";
        detail_emit::fields(w, c);
        out << "};\n";
      },
      e.coeffs);
  detail_emit::end(out, w, p, name, upper, guard, (name + "_estimator").c_str());
}

}  // namespace rkse::io
