#include "rkse/io/replay.hpp"

#include <charconv>
#include <cmath>
#include <deque>

#include "rkse/io/errors.hpp"
#include "rkse/io/sample_csv.hpp"

namespace rkse::io {

std::string format_double(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

ReplaySummary replay(const ReplayOptions& options, std::istream& in, const std::string& in_name, std::ostream& out) {
  ResetMode mode;
  if (options.estimator == "rkse") mode = ResetMode::reset;
  else if (options.estimator == "sse") mode = ResetMode::none;
  else throw InputError("--estimator: '" + options.estimator + "' is not one of sse, rkse");

  design::KinematicSpec spec = options.spec;
  design::require_positive("resolution_um", spec.resolution_um);
  SampleReader reader(in, in_name, spec.resolution_um, options.skip_bad_rows);
  // The nominal period: given, or the first interval of the log. Two samples are read ahead.
  std::deque<Sample> ahead;
  for (int i = 0; i < 2; ++i)
    if (auto s = reader.next()) ahead.push_back(*s);
  ReplaySummary sum;
  if (ahead.empty()) {
    out << kEstimateHeader << '\n';
    sum.bad_rows = reader.bad_rows();
    sum.first_bad = reader.first_bad();
    return sum;
  }
  if (!(spec.step_s > 0)) spec.step_s = ahead.size() > 1 ? ahead[1].t_s - ahead[0].t_s : 1e-3;
  const design::KinematicDesign d = design::design_kinematic(spec);
  sum.step_s = spec.step_s;
  KinematicEstimator<double> est(d.coeffs, mode);

  out << kEstimateHeader << '\n';
  bool first = true;
  double t_prev = 0;
  auto emit = [&](const Sample& s) {
    Status st;
    if (first) {
      const double y0 = options.initial_y_um.value_or(count_to_position(s.count, spec.resolution_um));
      st = est.init(s.count, s.a_m_mps2, y0 - count_to_position(s.count, spec.resolution_um),
                    options.initial_v_mps.value_or(0.0));
      first = false;
    } else {
      st = est.step(s.count, s.a_m_mps2, s.t_s - t_prev);
    }
    t_prev = s.t_s;
    sum.transition_resets += has(st, Status::transition_reset);
    sum.saturation_resets += has(st, Status::saturation_reset);
    sum.rediscretized += has(st, Status::rediscretized);
    sum.rejected_inputs += has(st, Status::input_rejected);
    ++sum.rows;
    out << format_double(s.t_s) << ',' << format_double(est.y_um()) << ',' << format_double(est.v_mps()) << '\n';
  };
  for (const Sample& s : ahead) emit(s);
  while (auto s = reader.next()) emit(*s);
  sum.bad_rows = reader.bad_rows();
  sum.first_bad = reader.first_bad();
  return sum;
}

}  // namespace rkse::io
