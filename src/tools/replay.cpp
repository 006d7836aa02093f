#include "rkse/tools/replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <type_traits>
#include <vector>

#include "rkse/common/metrics.hpp"
#include "rkse/design/errors.hpp"
#include "rkse/detail/count_delta.hpp"
#include "rkse/io/errors.hpp"
#include "rkse/io/format.hpp"

namespace rkse::tools {

namespace {

using Json = nlohmann::json;
using estimators::Family;
using estimators::Kind;
using estimators::SettingType;
using estimators::Value;

// The replay's own options (beside the registry's estimator settings): the scales, the period,
// the initial state and the sensor guard. The guard's are the --guard-* flags of `rkse replay`
// (cli::add_guard_flags), the same meanings.
struct Option {
  const char* name;
  SettingType type;
  void (*set)(ReplayOptions&, const Value&);
  bool needs_guard;
  bool (*applies)(const Kind&) = nullptr;  // nullptr: every estimator
};
double num(const Value& v) { return std::get<double>(v); }
const Option kOptions[] = {
    {"step_s", SettingType::positive, [](ReplayOptions& o, const Value& v) { o.step_s = num(v); }, false},
    {"resolution_um", SettingType::positive, [](ReplayOptions& o, const Value& v) { o.resolution_um = num(v); }, false},
    {"ky", SettingType::positive, [](ReplayOptions& o, const Value& v) { o.ky = num(v); }, false},
    {"initial_y_um", SettingType::finite, [](ReplayOptions& o, const Value& v) { o.initial_y_um = num(v); }, false,
     [](const Kind& k) { return k.family != Family::diff; }},  // diff's position is the reading
    {"initial_v_mps", SettingType::finite, [](ReplayOptions& o, const Value& v) { o.initial_v_mps = num(v); }, false},
    {"guard", SettingType::flag,
     [](ReplayOptions& o, const Value& v) {
       if (std::get<bool>(v)) o.guard = ReplayOptions::Guard{};
       else o.guard.reset();
     },
     false},
    {"guard_glitch_um", SettingType::non_negative, [](ReplayOptions& o, const Value& v) { o.guard->spec.edge_allowance_um = num(v); }, true},
    {"guard_accel_noise_mps2", SettingType::non_negative, [](ReplayOptions& o, const Value& v) { o.guard->accel_noise_mps2 = num(v); }, true},
    {"guard_adc_step_mps2", SettingType::non_negative, [](ReplayOptions& o, const Value& v) { o.guard->adc_step_mps2 = num(v); }, true},
    {"guard_accel_bias_mps2", SettingType::non_negative, [](ReplayOptions& o, const Value& v) { o.guard->spec.accel_bias_mps2 = num(v); }, true},
    {"guard_accel_range_mps2", SettingType::non_negative, [](ReplayOptions& o, const Value& v) { o.guard->spec.accel_range_mps2 = num(v); }, true},
    {"guard_dropout_samples", SettingType::integer,
     [](ReplayOptions& o, const Value& v) { o.guard->spec.accel_stuck_samples = static_cast<int>(std::get<std::int64_t>(v)); }, true},
    {"guard_tracker_hz", SettingType::non_negative, [](ReplayOptions& o, const Value& v) { o.guard->tracker_hz = num(v); }, true},
    {"guard_bias_tau_s", SettingType::non_negative, [](ReplayOptions& o, const Value& v) { o.guard->spec.bias_tau_s = num(v); }, true},
};

// The replay's own options, checked as the registry checks a setting; a dropout run is 0 or at
// least 2.
Value check_option(const Option& op, const Value& value, const std::string& label) {
  const estimators::SettingInfo info{op.name, "", op.type, 0, static_cast<double>(kMaxDropoutSamples), "", nullptr, nullptr, nullptr};
  const Value v = estimators::check_setting(info, value, label);
  if (op.type == SettingType::integer && std::get<std::int64_t>(v) == 1)
    throw io::InputError(label + ": value 1 is not a run (0: off, or at least 2)");
  return v;
}

// An option as the messages name it: the flag (--step-s) or the keyword (step_s).
std::string option_name(const ReplayOptions& o, std::string name) {
  if (o.keyword_names) return name;
  for (char& c : name)
    if (c == '_') c = '-';
  return "--" + name;
}

// Six significant digits: a period of 0.050000000000000044 s reads 0.05 s in a message.
std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g s", s);
  return buf;
}

// The nominal period: --step-s or the median of the log's first intervals, checked against each
// other and against a servo log's range.
void choose_period(const std::vector<io::Sample>& ahead, const io::SampleSource& source, const ReplayOptions& o,
                   ReplaySummary& sum) {
  const double given_s = o.step_s.value_or(0.0);
  const std::string step_name = option_name(o, "step_s");
  const std::string where = source.time_field(ahead.empty() ? 1 : ahead.front().line);
  const std::string unit_hint = source.time_unit_hint();
  const std::string range = "outside " + seconds(kMinPeriodS) + " - " + seconds(kMaxPeriodS) + " for a servo log";
  if (ahead.size() >= 2) {
    std::vector<double> d;
    for (std::size_t k = 1; k < ahead.size() && d.size() < static_cast<std::size_t>(kPeriodIntervals); ++k)
      d.push_back(ahead[k].t_s - ahead[k - 1].t_s);
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    double median = d[d.size() / 2];
    if (d.size() % 2 == 0) median = 0.5 * (median + *std::max_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2)));
    // To 12 significant digits: a difference of two decimal time stamps carries rounding noise of
    // ~1e-16 relative (0.00015 - 0.0001 = 4.9999999999999996e-05); the logger's period is the
    // decimal. The change (< 5e-13 relative) is far inside the 1 ppm of an off-nominal period.
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.12g", median);
    median = std::strtod(buf, nullptr);
    sum.log_step_s = median;
    const std::string log_period = "the log's sample period is " + seconds(median) + " (median of its first " +
                                   (d.size() == 1 ? std::string("interval)") : std::to_string(d.size()) + " intervals)");
    if (given_s > 0 && std::fabs(median - given_s) > kPeriodTolerance * given_s)
      throw io::InputError(where + log_period + " but " + step_name + " is " + seconds(given_s) + ": they differ by more than " +
                           io::format_double(kPeriodTolerance * 100) + " %" + unit_hint);
    if (!(median >= kMinPeriodS && median <= kMaxPeriodS)) throw io::InputError(where + log_period + ", " + range + unit_hint);
  }
  if (given_s > 0) {
    if (!(given_s >= kMinPeriodS && given_s <= kMaxPeriodS))
      throw io::InputError(step_name + ": " + seconds(given_s) + " is " + range);
    sum.step_s = given_s;
    sum.step_source = "--step-s";
  } else if (sum.log_step_s) {
    sum.step_s = *sum.log_step_s;
    sum.step_source = "log";
  } else {
    sum.step_s = 1e-3;  // fewer than two rows: no step is taken, any valid period will do
    sum.step_source = "default";
  }
}

struct VelocityFit {
  double v_mps = 0, std_mps = 0;
  std::uint64_t transitions = 0;
};

// Velocity at t_0 from the count transitions of the first rows (docs/estimators.md "Replay"): a
// transition between samples k-1 and k puts the stage on the boundary between the two cells at
// about (t_{k-1} + t_k) / 2; the accelerometer's double integral (a_m held per sample) is taken
// out, and a least-squares line through the points gives y(t_0) and v(t_0).
VelocityFit fit_initial_velocity(const std::vector<io::Sample>& rows, double delta_um, double ky) {
  VelocityFit f;
  if (rows.size() < 2) return f;
  const double t0 = rows.front().t_s;
  std::size_t m = rows.size() - 1;  // the window: the first kInitWindowS, at least kInitMinIntervals intervals
  while (m > static_cast<std::size_t>(kInitMinIntervals) && rows[m].t_s - t0 > kInitWindowS) --m;
  double vel = 0, dis = 0;  // integral and double integral of a_m, m/s and m
  double sx = 0, sz = 0, sxx = 0, sxz = 0, szz = 0;
  std::uint64_t n = 0;
  for (std::size_t k = 1; k <= m; ++k) {
    const double dt = rows[k].t_s - rows[k - 1].t_s, a = rows[k - 1].a_m_mps2;
    if (rows[k].count != rows[k - 1].count) {
      const double half = 0.5 * dt;
      const double x = rows[k - 1].t_s + half - t0;
      const double boundary = 0.5 * (detail::count_delta<double>(rows[k - 1].count, rows[0].count) +
                                     detail::count_delta<double>(rows[k].count, rows[0].count)) * delta_um;
      const double z = boundary - ky * (dis + vel * half + 0.5 * a * half * half);
      sx += x;
      sz += z;
      sxx += x * x;
      sxz += x * z;
      szz += z * z;
      ++n;
    }
    dis += vel * dt + 0.5 * a * dt * dt;
    vel += a * dt;
  }
  f.transitions = n;
  const double span = rows[m].t_s - t0;
  const double floor_mps = delta_um / (ky * span);  // the velocity a window of one cell resolves
  f.std_mps = floor_mps;
  if (n < 2) return f;
  const double nn = static_cast<double>(n);
  const double cxx = sxx - sx * sx / nn, cxz = sxz - sx * sz / nn, czz = szz - sz * sz / nn;
  if (!(cxx > 0)) return f;
  const double slope = cxz / cxx;  // um/s
  f.v_mps = slope / ky;
  if (n > 2) {
    const double s2 = std::max(0.0, czz - slope * cxz) / (nn - 2);
    f.std_mps = std::max(floor_mps, std::sqrt(s2 / cxx) / ky);
  }
  return f;
}

// Ring of the last samples' cell exits (constant memory): the convergence check.
class ExitWindow {
 public:
  explicit ExitWindow(std::size_t capacity) : bits_(std::max<std::size_t>(capacity, 1), 0) {}
  void push(bool exit) {
    bits_[next_] = exit ? 1 : 0;
    next_ = (next_ + 1) % bits_.size();
  }
  /// Exits among the last n pushed (n <= capacity and <= pushed).
  std::uint64_t last(std::size_t n) const {
    std::uint64_t c = 0;
    for (std::size_t i = 0; i < n; ++i) c += bits_[(next_ + bits_.size() - 1 - i) % bits_.size()];
    return c;
  }
  std::size_t capacity() const { return bits_.size(); }

 private:
  std::vector<std::uint8_t> bits_;
  std::size_t next_ = 0;
};

template <class E>
void run(E& est, const ReplayOptions& o, const estimators::Scales& spec, const std::vector<io::Sample>& ahead,
         io::SampleSource& source, EstimateSink& sink, ReplaySummary& sum) {
  bool first = true;
  double t_prev = 0;
  ExitWindow exits(static_cast<std::size_t>(std::ceil(kConvergenceWindowS / spec.step_s)));
  common::ErrorAccumulator err_y, err_q, err_v;  // the project's one metric
  const double half_cell = 0.5 * spec.resolution_um * (1 + 1e-6);
  auto emit = [&](const io::Sample& s) {
    Status st;
    if (first) {
      st = est.init(s.count, s.a_m_mps2, sum.initial_y_um - s.y_q_um, sum.initial_v_mps);
      first = false;
    } else {
      if constexpr (std::is_same<E, estimators::AnyEstimator<double>>::value)
        st = est.step(s.count, s.a_m_mps2, s.t_s - t_prev, s.t_s - s.t_edge_s);  // edge kinds: step_edge
      else
        st = est.step(s.count, s.a_m_mps2, s.t_s - t_prev);
    }
    t_prev = s.t_s;
    sum.transition_resets += has(st, Status::transition_reset);
    sum.saturation_resets += has(st, Status::saturation_reset);
    sum.rediscretized += has(st, Status::rediscretized);
    sum.refused_steps += has(st, Status::step_rejected);
    sum.rejected_inputs += has(st, Status::input_rejected);
    sum.state_fallbacks += has(st, Status::state_fallback);
    sum.encoder_glitches += has(st, Status::encoder_glitch);
    sum.encoder_reanchors += has(st, Status::encoder_reanchored);
    sum.encoder_stuck += has(st, Status::encoder_stuck);
    sum.accel_saturated += has(st, Status::accel_saturated);
    sum.accel_stuck += has(st, Status::accel_stuck);
    ++sum.rows;
    const double y = est.y_um(), v = est.v_mps();
    exits.push(has(st, Status::saturation_reset) || std::fabs(y - s.y_q_um) > half_cell);
    if (sum.has_truth) {
      err_y.add(s.t_s, y - s.y_true_um);
      err_q.add(s.t_s, s.y_q_um - s.y_true_um);
    }
    if (sum.has_v_truth) err_v.add(s.t_s, v - s.v_true_mps);
    sink.row(s, y, v, st);
  };
  for (const io::Sample& s : ahead) emit(s);
  while (auto s = source.next()) emit(*s);
  if (sum.rows > 0 && sum.has_truth) {
    const common::ErrorStats e = err_y.stats();
    sum.truth_rms_um = e.rms;
    sum.truth_max_um = e.max_abs;
    sum.truth_max_at_s = e.t_max_s;
    sum.quantizer_rms_um = err_q.stats().rms;
  }
  if (sum.rows > 0 && sum.has_v_truth) sum.truth_rms_v_mps = err_v.stats().rms;
  sum.convergence_window_rows = std::min<std::uint64_t>(exits.capacity(), sum.rows / 4);
  if (sum.convergence_window_rows >= kConvergenceMinRows) {
    sum.convergence_checked = true;
    sum.convergence_cell_exits = exits.last(static_cast<std::size_t>(sum.convergence_window_rows));
    const double fraction = static_cast<double>(sum.convergence_cell_exits) / static_cast<double>(sum.convergence_window_rows);
    const double limit = 1 / std::sqrt(12.0);
    if (fraction > limit) {
      sum.converged = false;
      sum.warnings.push_back(
          "estimator '" + o.estimator + "' has not converged: its estimate left the encoder's cell on " +
          io::format_double(std::round(fraction * 1000) / 10) + " % of the last " +
          std::to_string(sum.convergence_window_rows) + " samples, more than 1/sqrt(12) = 28.9 %, so its error there is " +
          "larger than the encoder's own (Delta/sqrt(12)); check the initial state (--initial-v-mps) and the settings");
    }
  }
}

// What replay() checks before it reads a sample: the estimator's name, its settings, the
// resolution, the period.
const Kind& check_options(const ReplayOptions& o) {
  const Kind& kind = replay_kind(o);
  replay_settings(o);
  if (kind.edge && o.guard)
    throw io::InputError(option_name(o, "guard") + ": " + option_name(o, "estimator") + " " + o.estimator +
                         " takes edge times, which the sensor guard does not check (use rkse_ct or rkse behind the guard)");
  design::require_positive("resolution_um", o.resolution_um);
  if (o.step_s) design::require_positive("step_s", *o.step_s);
  return kind;
}

// rkse replay's output: the CSV t_s,y_hat_um,v_hat_mps and the plot's trace.
class CsvSink final : public EstimateSink {
 public:
  CsvSink(std::ostream& out, std::ostream* trace, bool flush) : out_(out), trace_(trace), flush_(flush) {}
  void start(const ReplaySummary& sum) override {
    truth_ = sum.has_truth;
    v_truth_ = sum.has_v_truth;
    out_ << kEstimateHeader << '\n';
    if (trace_)
      *trace_ << "t_s,y_q_um,y_hat_um,v_hat_mps" << (truth_ ? ",y_true_um" : "") << (v_truth_ ? ",v_true_mps" : "") << '\n';
  }
  void row(const io::Sample& s, double y, double v, Status) override {
    line_.clear();
    io::append_double(line_, s.t_s);
    line_ += ',';
    io::append_double(line_, y);
    line_ += ',';
    io::append_double(line_, v);
    line_ += '\n';
    out_ << line_;
    if (flush_) out_.flush();
    if (trace_) {
      line_.clear();
      for (double x : {s.t_s, s.y_q_um, y, v}) {
        io::append_double(line_, x);
        line_ += ',';
      }
      if (truth_) {
        io::append_double(line_, s.y_true_um);
        line_ += ',';
      }
      if (v_truth_) {
        io::append_double(line_, s.v_true_mps);
        line_ += ',';
      }
      line_.back() = '\n';
      *trace_ << line_;
    }
  }

 private:
  std::ostream& out_;
  std::ostream* trace_;
  bool flush_, truth_ = false, v_truth_ = false;
  std::string line_;
};

}  // namespace

const Kind& replay_kind(const ReplayOptions& o) {
  const Kind* k = estimators::find(o.estimator);
  if (!k || !k->on(estimators::kReplay))
    throw io::InputError(option_name(o, "estimator") + ": '" + o.estimator + "' is not one of " +
                         estimators::names(estimators::kReplay));
  return *k;
}

estimators::Settings replay_settings(const ReplayOptions& o) {
  const Kind& k = replay_kind(o);
  estimators::Settings s = estimators::defaults(k);
  try {
    estimators::apply_settings(k, s, o.settings, [&](const std::string& n) { return option_name(o, n); },
                               option_name(o, "estimator"));
  } catch (const estimators::SettingError& e) {
    throw io::InputError(e.what());
  }
  return s;
}

std::string option_label(const ReplayOptions& o, const std::string& name) { return option_name(o, name); }

double default_tracker_hz(double step_s) { return std::min(250.0, 0.25 / step_s); }

design::GuardDesign design_guard_flags(const design::GuardSpec& spec, double delta_um, double step_s, double ky,
                                       const std::string& prefix) {
  try {
    return design::design_guard(spec, delta_um, step_s, ky);
  } catch (const design::DesignError& e) {
    std::string p = e.parameter();
    if (p == "edge_allowance_um") p = "glitch_um";
    if (p == "accel_stuck_samples") p = "dropout_samples";
    throw design::DesignError(prefix + p, std::string(e.what()).substr(e.parameter().size() + 2));
  }
}

AccelNoise estimate_accel_noise(const std::vector<io::Sample>& rows, bool upper_bound) {
  AccelNoise n;
  n.samples = rows.size();
  if (rows.size() < 3) return n;
  std::vector<double> d2;
  for (std::size_t k = 2; k < rows.size(); ++k)
    d2.push_back(std::fabs(rows[k].a_m_mps2 - 2 * rows[k - 1].a_m_mps2 + rows[k - 2].a_m_mps2));
  std::nth_element(d2.begin(), d2.begin() + static_cast<std::ptrdiff_t>(d2.size() / 2), d2.end());
  double spread = 1.4826 * d2[d2.size() / 2];
  if (spread == 0) {  // a coarse ADC: most second differences are 0; their RMS instead
    double ss = 0;
    for (double x : d2) ss += x * x;
    spread = std::sqrt(ss / static_cast<double>(d2.size()));
  }
  n.sigma_mps2 = spread / std::sqrt(6.0) * (upper_bound ? 1 + 4.7 / std::sqrt(static_cast<double>(d2.size())) : 1.0);
  std::vector<double> a;
  for (const io::Sample& r : rows) a.push_back(r.a_m_mps2);
  std::sort(a.begin(), a.end());
  double gap = 0;
  for (std::size_t k = 1; k < a.size(); ++k)
    if (a[k] > a[k - 1] && (gap == 0 || a[k] - a[k - 1] < gap)) gap = a[k] - a[k - 1];
  n.adc_step_mps2 = gap;
  return n;
}

namespace {

// The start of a log, shared by replay and load_log: the source's units and columns, the rows read
// ahead (the period's intervals, the initial-velocity window, at least `min_rows` more when the
// log has them), the period, the initial state (docs/estimators.md "Replay"). Fills sum and
// spec.step_s; returns the fit.
VelocityFit start_log(const ReplayOptions& o, io::SampleSource& source, std::vector<io::Sample>& ahead,
                      std::size_t min_rows, ReplaySummary& sum, estimators::Scales& spec) {
  sum.time_unit = source.time_unit();
  sum.position_unit = source.position_unit();
  sum.notes = source.notes();
  sum.has_truth = source.has_y_true();
  sum.has_v_truth = source.has_v_true();
  // Read-ahead (bounded): the period from the first intervals, then the initial-velocity window.
  auto read_ahead = [&] {
    auto s = source.next();
    if (s) ahead.push_back(*s);
    return s.has_value();
  };
  while (ahead.size() <= static_cast<std::size_t>(kPeriodIntervals) && read_ahead()) {
  }
  choose_period(ahead, source, o, sum);
  spec.step_s = sum.step_s;
  if (ahead.size() > static_cast<std::size_t>(kPeriodIntervals)) {
    while (ahead.size() < kReadAheadRows && ahead.back().t_s - ahead.front().t_s < kInitWindowS && read_ahead()) {
    }
  }
  // The initial-velocity fit uses the first kInitWindowS; a caller may want more rows.
  std::size_t init_rows = ahead.size();
  if (ahead.size() > static_cast<std::size_t>(kPeriodIntervals))
    while (ahead.size() < std::max(min_rows, init_rows) && read_ahead()) {
    }
  init_rows = std::min(init_rows, ahead.size());
  const VelocityFit fit = fit_initial_velocity(
      std::vector<io::Sample>(ahead.begin(), ahead.begin() + static_cast<std::ptrdiff_t>(init_rows)), spec.resolution_um, spec.ky);
  sum.initial_transitions = fit.transitions;
  sum.log_v_mps = fit.v_mps;
  sum.log_v_std_mps = fit.std_mps;
  sum.initial_v_mps = o.initial_v_mps.value_or(fit.v_mps);
  sum.initial_v_source = o.initial_v_mps ? "option" : "log";
  if (!ahead.empty()) sum.initial_y_um = o.initial_y_um.value_or(ahead.front().y_q_um);
  return fit;
}

// rkse replay's CSV reader for the options (check_options first).
io::SampleReader open_reader(const ReplayOptions& o, std::istream& in, const std::string& in_name) {
  io::SampleFormat format;
  format.time_unit = o.time_unit;
  format.position_unit = o.position_unit;
  format.resolution_um = o.resolution_um;
  format.resolution_given = o.resolution_given;
  format.skip_bad_rows = o.skip_bad_rows;
  return io::SampleReader(in, in_name, format);
}

// pf: the particles' velocity spread covers the log's evidence: the distance from a given
// initial velocity to the fitted one plus 3 standard deviations of the fit.
double pf_velocity_spread(const ReplaySummary& sum) {
  return std::fabs(sum.initial_v_mps - sum.log_v_mps) + 3 * sum.log_v_std_mps;
}

estimators::Scales scales_of(const ReplayOptions& o) {
  estimators::Scales sc;
  sc.resolution_um = o.resolution_um;
  sc.ky = o.ky;
  return sc;
}

}  // namespace

estimators::AnyEstimator<double> make_replay_estimator(const ReplayOptions& o, const estimators::Settings& s,
                                                       const estimators::Scales& scales, const ReplaySummary& start) {
  const Kind& k = replay_kind(o);
  estimators::AnyEstimator<double> e = estimators::make(k, s, scales);
  if (const auto* p = std::get_if<estimators::ParticleFilter<double>>(&e.variant())) {
    estimators::PfCoeffs<double> c = p->coeffs();
    c.initial_v_std_mps = std::max(c.initial_v_std_mps, pf_velocity_spread(start));
    return estimators::AnyEstimator<double>(k, estimators::AnyEstimator<double>::Variant(std::in_place_index<5>, c));
  }
  return e;
}

LoadedLog load_log(const ReplayOptions& o, io::SampleSource& source) {
  check_options(o);
  LoadedLog log;
  log.scales = scales_of(o);
  start_log(o, source, log.rows, 0, log.start, log.scales);
  while (auto s = source.next()) log.rows.push_back(*s);
  log.start.rows = log.rows.size();
  log.start.bad_rows = source.bad_rows();
  log.start.first_bad = source.first_bad();
  return log;
}

LoadedLog load_log(const ReplayOptions& o, std::istream& in, const std::string& in_name) {
  check_options(o);
  io::SampleReader reader = open_reader(o, in, in_name);
  return load_log(o, reader);
}

namespace {
// Rows already in memory as a source (rkse tune's surrogate logs).
class RowSource final : public io::SampleSource {
 public:
  RowSource(const std::vector<io::Sample>& rows, bool truth, bool v_truth) : rows_(rows), truth_(truth), v_truth_(v_truth) {}
  std::optional<io::Sample> next() override {
    if (i_ >= rows_.size()) return std::nullopt;
    return rows_[i_++];
  }
  io::TimeUnit time_unit() const override { return io::TimeUnit::s; }
  io::PositionUnit position_unit() const override { return io::PositionUnit::um; }
  bool has_y_true() const override { return truth_; }
  bool has_v_true() const override { return v_truth_; }
  bool has_edge() const override { return false; }
  std::string time_field(std::uint64_t line) const override { return "t_s[" + std::to_string(line) + "]: "; }
  std::string time_unit_hint() const override { return ""; }

 private:
  const std::vector<io::Sample>& rows_;
  std::size_t i_ = 0;
  bool truth_, v_truth_;
};
}  // namespace

LoadedLog load_rows(const ReplayOptions& o, std::vector<io::Sample> rows, bool has_truth, bool has_v_truth) {
  RowSource source(rows, has_truth, has_v_truth);
  return load_log(o, source);
}

ReplaySummary replay(const ReplayOptions& o, io::SampleSource& source, EstimateSink& sink) {
  const Kind& kind = check_options(o);
  const estimators::Settings settings = replay_settings(o);
  estimators::Scales spec = scales_of(o);
  ReplaySummary sum;
  std::vector<io::Sample> ahead;
  if (kind.edge && !source.has_edge())
    throw io::InputError(option_name(o, "estimator") + " " + o.estimator + ": the log has no column '" +
                         io::edge_column(source.time_unit()) + "' (the time of the latest count change)");
  const VelocityFit fit = start_log(o, source, ahead, o.guard ? kNoiseRows : 0, sum, spec);
  sink.start(sum);
  if (!ahead.empty()) {
    estimators::AnyEstimator<double> base = make_replay_estimator(o, settings, spec, sum);
    if (const auto* p = std::get_if<estimators::ParticleFilter<double>>(&base.variant()))
      sum.pf_initial_v_std_mps = p->coeffs().initial_v_std_mps;
    if (!o.guard) {
      run(base, o, spec, ahead, source, sink, sum);
    } else {
      design::GuardSpec g = o.guard->spec;
      const AccelNoise noise = estimate_accel_noise(ahead);
      g.accel_noise_mps2 = o.guard->accel_noise_mps2.value_or(noise.sigma_mps2);
      g.adc_step_mps2 = o.guard->adc_step_mps2.value_or(noise.adc_step_mps2);
      sum.guard_noise_source = o.guard->accel_noise_mps2 ? "option" : "log";
      sum.guard_adc_source = o.guard->adc_step_mps2 ? "option" : "log";
      g.tracker_hz = o.guard->tracker_hz.value_or(default_tracker_hz(spec.step_s));
      // The start's errors: the initial velocity against the fit (z of its standard deviations
      // beyond their distance), the initial position against the first reading's cell.
      const double z = design::normal_two_sided_quantile(g.false_alarm_probability);
      g.initial_v_error_mps = std::fabs(sum.initial_v_mps - fit.v_mps) + z * fit.std_mps;
      g.initial_y_error_um = std::fabs(sum.initial_y_um - ahead.front().y_q_um) + 0.5 * spec.resolution_um;
      sum.guard_design = design_guard_flags(g, base.coeffs());
      SensorGuard<estimators::AnyEstimator<double>, double> est(std::move(base), sum.guard_design->config);
      run(est, o, spec, ahead, source, sink, sum);
    }
  }
  sum.bad_rows = source.bad_rows();
  sum.first_bad = source.first_bad();
  // Where the settings came from (docs/estimators.md "Tuning": the defaults cannot know the sensor).
  std::vector<std::string> left;
  for (const std::string& t : kind.tuned) {
    bool given = false;
    for (const auto& g : o.settings) {
      const estimators::SettingInfo* info = estimators::find_setting(g.first);
      given = given || g.first == t || (info && info->alias_of && t == info->alias_of);
    }
    if (!given) left.push_back(t);
  }
  sum.setting_source = o.tuned ? "tuned" : left.empty() ? "given" : "default";
  if (sum.setting_source == "default") {
    std::string list;
    for (const std::string& t : left) {
      list += (list.empty() ? "" : ", ") + t + " = ";  // the settings' names: the same summary for flags and keywords
      std::visit([&](const auto& v) {
        using V = std::decay_t<decltype(v)>;
        if constexpr (std::is_same<V, std::string>::value) list += v;
        else if constexpr (std::is_same<V, double>::value) list += io::format_double(v);
        else list += std::to_string(v);
      }, estimators::setting_value(settings, t));
    }
    sum.setting_warning = "the defaults " + list + " may not fit this log's sensors: `rkse tune` chooses " +
                          (left.size() > 1 ? "them" : "it") + " from the log (or `rkse replay --tune`)";
  }
  if (sum.refused_steps > 0)
    sum.warnings.push_back(std::to_string(sum.refused_steps) + " samples refused by the estimator (unusable period): " +
                           "it kept its state over them");
  if (sum.state_fallbacks > 0)
    sum.warnings.push_back(std::to_string(sum.state_fallbacks) + " samples on which the estimator's state overflowed " +
                           "(inputs far out of range): it restarted at the encoder reading at rest");
  if (sum.bad_rows > 0)
    sum.warnings.push_back(std::to_string(sum.bad_rows) + " bad rows skipped (first: " + sum.first_bad + ")");
  return sum;
}

ReplaySummary replay(const ReplayOptions& o, std::istream& in, const std::string& in_name, std::ostream& out,
                     std::ostream* trace) {
  check_options(o);  // before the header is read
  io::SampleReader reader = open_reader(o, in, in_name);
  CsvSink sink(out, trace, o.flush_rows);
  return replay(o, reader, sink);
}

void set_replay_options(ReplayOptions& o, const std::vector<std::pair<std::string, OptionValue>>& values) {
  const Kind& kind = replay_kind(o);
  // The guard first: its settings need it.
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& [name, value] : values) {
      if ((name == "guard") != (pass == 0)) continue;
      const std::string label = option_name(o, name);
      const Option* option = nullptr;
      for (const Option& op : kOptions)
        if (name == op.name) option = &op;
      if (!option) {
        if (!estimators::find_setting(name)) throw io::InputError(label + ": not a setting of the replay");
        o.settings.emplace_back(name, value);  // checked against the estimator below
        continue;
      }
      if (option->applies && !option->applies(kind))
        throw io::InputError(label + ": " + option_name(o, "estimator") + " " + o.estimator +
                             " does not use it (a setting of every estimator but diff: its position is the reading)");
      if (option->needs_guard && !o.guard)
        throw io::InputError(label + ": needs " + option_name(o, "guard") + (o.keyword_names ? "=True" : ""));
      try {
        option->set(o, check_option(*option, value, label));
      } catch (const estimators::SettingError& e) {
        throw io::InputError(e.what());
      }
    }
  replay_settings(o);  // every estimator setting checked now, naming the keyword
}

std::vector<std::string> replay_option_names() {
  std::vector<std::string> n;
  for (const estimators::SettingInfo& s : estimators::setting_table()) n.emplace_back(s.name);
  for (const Option& op : kOptions) n.emplace_back(op.name);
  return n;
}

Json summary_json(const ReplaySummary& s, const ReplayOptions& o) {
  Json j;
  j["rows"] = s.rows;
  j["bad_rows"] = s.bad_rows;
  j["step_s"] = s.step_s;
  j["step_source"] = s.step_source;
  j["log_step_s"] = s.log_step_s ? Json(*s.log_step_s) : Json(nullptr);
  j["time_unit"] = std::string(io::unit_name(s.time_unit));
  j["position_unit"] = std::string(io::unit_name(s.position_unit));
  j["estimator"] = o.estimator;
  // The estimator's settings as used (its row's defaults and what was given), and the scales.
  Json settings = Json::object();
  const Kind& kind = replay_kind(o);
  const estimators::Settings used = replay_settings(o);
  for (const std::string& name : kind.settings) {
    const estimators::SettingInfo* info = estimators::find_setting(name);
    if (info->alias_of) continue;  // another unit of a setting listed under its own name
    std::visit([&](const auto& v) { settings[name] = v; }, info->get(used));
  }
  settings["resolution_um"] = o.resolution_um;
  settings["ky"] = o.ky;
  j["settings"] = settings;
  j["initial"] = {{"y_um", s.initial_y_um},
                  {"v_mps", s.initial_v_mps},
                  {"v_source", s.initial_v_source},
                  {"log_v_mps", s.log_v_mps},
                  {"log_v_std_mps", s.log_v_std_mps},
                  {"transitions", s.initial_transitions}};
  if (o.estimator == "pf") j["initial"]["pf_v_std_mps"] = s.pf_initial_v_std_mps;
  j["transition_resets"] = s.transition_resets;
  j["saturation_resets"] = s.saturation_resets;
  j["off_nominal_periods"] = s.rediscretized;
  j["refused_steps"] = s.refused_steps;
  j["rejected_inputs"] = s.rejected_inputs;
  j["state_fallbacks"] = s.state_fallbacks;
  j["convergence"] = {{"checked", s.convergence_checked},
                      {"converged", s.converged},
                      {"window_rows", s.convergence_window_rows},
                      {"cell_exits", s.convergence_cell_exits},
                      {"limit_fraction", 1 / std::sqrt(12.0)}};
  j["warnings"] = s.warnings;
  j["notes"] = s.notes;
  j["setting_source"] = s.setting_source;
  j["setting_warning"] = s.setting_warning.empty() ? Json(nullptr) : Json(s.setting_warning);
  if (o.tuned) j["tune"] = *o.tuned;
  j["guard"] = {{"enabled", o.guard.has_value()},
                {"glitches", s.encoder_glitches},
                {"reanchors", s.encoder_reanchors},
                {"stuck_samples", s.encoder_stuck},
                {"dropout_samples", s.accel_stuck},
                {"accel_saturated_samples", s.accel_saturated}};
  if (s.guard_design) {
    // What the thresholds were derived from, and the derived numbers (docs/estimators.md "Sensor faults").
    const design::GuardDesign& d = *s.guard_design;
    Json cfg = Json::object();
#define RKSE_GUARD_JSON(name, def, doc) cfg[#name] = d.config.name;
    RKSE_GUARD_CONFIG_FIELDS(RKSE_GUARD_JSON, RKSE_GUARD_JSON)
#undef RKSE_GUARD_JSON
    j["guard"]["design"] = {{"accel_noise_mps2", d.spec.accel_noise_mps2},
                            {"accel_noise_source", s.guard_noise_source},
                            {"adc_step_mps2", d.spec.adc_step_mps2},
                            {"adc_step_source", s.guard_adc_source},
                            {"accel_bias_mps2", d.spec.accel_bias_mps2},
                            {"initial_v_error_mps", d.spec.initial_v_error_mps ? Json(*d.spec.initial_v_error_mps) : Json(nullptr)},
                            {"initial_y_error_um", d.spec.initial_y_error_um ? Json(*d.spec.initial_y_error_um) : Json(nullptr)},
                            {"false_alarm_probability", d.spec.false_alarm_probability},
                            {"z", d.z},
                            {"tracker_hz", d.spec.tracker_hz},
                            {"v_quantisation_mps", d.v_quantisation_mps},
                            {"v_noise_std_mps", d.v_noise_std_mps},
                            {"v_bias_mps", d.v_bias_mps},
                            {"v_motion_noise_mps", d.v_motion_noise_mps},
                            {"reference_bandwidth_hz", d.reference_bandwidth_hz},
                            {"config", cfg}};
  }
  if (s.has_truth || s.has_v_truth) {
    auto y = [&](double x) { return s.has_truth ? Json(x) : Json(nullptr); };
    j["truth"] = {{"rms_um", y(s.truth_rms_um)},
                  {"max_um", y(s.truth_max_um)},
                  {"max_at_s", y(s.truth_max_at_s)},
                  {"quantizer_rms_um", y(s.quantizer_rms_um)},
                  {"rms_v_mps", s.has_v_truth ? Json(s.truth_rms_v_mps) : Json(nullptr)}};
  }
  return j;
}

}  // namespace rkse::tools
