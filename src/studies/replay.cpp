#include "rkse/studies/replay.hpp"

#include <cmath>
#include <deque>

#include "rkse/io/errors.hpp"
#include "rkse/io/format.hpp"
#include "rkse/io/sample_csv.hpp"
#include "rkse/pf/any_estimator.hpp"
#include "rkse/pf/design.hpp"

namespace rkse::studies {

namespace {

pf::AnyEstimator<double> make_estimator(const ReplayOptions& o, const design::KinematicSpec& spec) {
  const auto kind = pf::parse_estimator(o.estimator);
  if (!kind) throw io::InputError("--estimator: '" + o.estimator + "' is not one of sse, rkse, kkf, pll, diff, pf");
  design::KalmanSpec ks = o.kalman;
  ks.resolution_um = spec.resolution_um;
  ks.step_s = spec.step_s;
  ks.ky = spec.ky;
  switch (*kind) {
    case pf::EstimatorKind::sse: return pf::AnyEstimator<double>::sse(design::design_kinematic(spec).coeffs);
    case pf::EstimatorKind::rkse: return pf::AnyEstimator<double>::rkse(design::design_kinematic(spec).coeffs);
    case pf::EstimatorKind::kkf:
    case pf::EstimatorKind::kkf_bias: return pf::AnyEstimator<double>::kkf(design::design_kalman(ks).coeffs, ks.bias_state);
    case pf::EstimatorKind::pll:
      return pf::AnyEstimator<double>::pll(design::design_pll({spec.bandwidth_hz, spec.resolution_um, spec.step_s, spec.ky}).coeffs);
    case pf::EstimatorKind::diff:
      return pf::AnyEstimator<double>::diff(design::design_diff({spec.bandwidth_hz, spec.resolution_um, spec.step_s, spec.ky}).coeffs);
    case pf::EstimatorKind::pf: {
      ks.bias_state = false;
      return pf::AnyEstimator<double>::pf(pf::pf_coeffs(design::design_kalman(ks), o.particles, o.seed));
    }
  }
  throw io::InputError("--estimator: '" + o.estimator + "' is not supported");
}

template <class E>
void run(E& est, const ReplayOptions& options, const design::KinematicSpec& spec, std::deque<io::Sample>& ahead,
         io::SampleReader& reader, std::ostream& out, ReplaySummary& sum) {
  bool first = true;
  double t_prev = 0;
  std::string line;
  auto emit = [&](const io::Sample& s) {
    Status st;
    if (first) {
      const double y0 = options.initial_y_um.value_or(count_to_position(s.count, spec.resolution_um));
      st = est.init(s.count, s.a_m_mps2, y0 - count_to_position(s.count, spec.resolution_um), options.initial_v_mps.value_or(0.0));
      first = false;
    } else {
      st = est.step(s.count, s.a_m_mps2, s.t_s - t_prev);
    }
    t_prev = s.t_s;
    sum.transition_resets += has(st, Status::transition_reset);
    sum.saturation_resets += has(st, Status::saturation_reset);
    sum.rediscretized += has(st, Status::rediscretized);
    sum.rejected_inputs += has(st, Status::input_rejected);
    sum.encoder_glitches += has(st, Status::encoder_glitch);
    sum.encoder_reanchors += has(st, Status::encoder_reanchored);
    sum.encoder_stuck += has(st, Status::encoder_stuck);
    sum.accel_saturated += has(st, Status::accel_saturated);
    sum.accel_stuck += has(st, Status::accel_stuck);
    ++sum.rows;
    line.clear();
    io::append_double(line, s.t_s);
    line += ',';
    io::append_double(line, est.y_um());
    line += ',';
    io::append_double(line, est.v_mps());
    line += '\n';
    out << line;
  };
  for (const io::Sample& s : ahead) emit(s);
  while (auto s = reader.next()) emit(*s);
}

}  // namespace

ReplaySummary replay(const ReplayOptions& options, std::istream& in, const std::string& in_name, std::ostream& out) {
  if (!pf::parse_estimator(options.estimator))
    throw io::InputError("--estimator: '" + options.estimator + "' is not one of sse, rkse, kkf, pll, diff, pf");
  design::KinematicSpec spec = options.spec;
  design::require_positive("resolution_um", spec.resolution_um);
  io::SampleReader reader(in, in_name, spec.resolution_um, options.skip_bad_rows);
  // The nominal period: given, or the first interval of the log. Two samples are read ahead.
  std::deque<io::Sample> ahead;
  for (int i = 0; i < 2; ++i)
    if (auto s = reader.next()) ahead.push_back(*s);
  ReplaySummary sum;
  out << kEstimateHeader << '\n';
  if (ahead.empty()) {
    sum.bad_rows = reader.bad_rows();
    sum.first_bad = reader.first_bad();
    return sum;
  }
  if (!(spec.step_s > 0)) spec.step_s = ahead.size() > 1 ? ahead[1].t_s - ahead[0].t_s : 1e-3;
  sum.step_s = spec.step_s;
  if (!options.guard) {
    pf::AnyEstimator<double> est = make_estimator(options, spec);
    run(est, options, spec, ahead, reader, out, sum);
  } else {
    GuardConfig<double> g = *options.guard;
    g.ky = spec.ky;
    g.delta_um = spec.resolution_um;
    g.step_s = spec.step_s;
    SensorGuard<pf::AnyEstimator<double>, double> est(make_estimator(options, spec), g);
    run(est, options, spec, ahead, reader, out, sum);
  }
  sum.bad_rows = reader.bad_rows();
  sum.first_bad = reader.first_bad();
  return sum;
}

}  // namespace rkse::studies
