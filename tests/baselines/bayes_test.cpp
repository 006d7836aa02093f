// The converged Bayesian reference (rkse::estimators::run_bayes, issue 17 item 1) against independent
// results: the Kalman prediction where the cell never cuts, rejection sampling of the exact
// posterior on a short log, convergence in the particle count, determinism, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "rkse/estimators/bayes_filter.hpp"
#include "rkse/quantizer.hpp"
#include "rkse/common/random.hpp"

namespace {

using rkse::Count;
using rkse::estimators::BayesConfig;
using rkse::estimators::BayesModel;
using rkse::estimators::run_bayes;

constexpr double kUm = 1e6;  // um per m

// The model's tilde recursion (bayes_filter.hpp) in um, um/s: one step driven by alpha = a + n.
struct Tilde {
  double y, v;
};
Tilde step(const BayesModel& m, Tilde x, double alpha_um) {
  const double h = m.step_s;
  return {x.y + h * x.v + (0.5 + m.newest_v_weight) * h * h * alpha_um, x.v + h * alpha_um};
}

// A log of a known motion: y(t) = A sin(2 pi f t) + v0 t (um), a_m = a(t_k) - noise.
struct Log {
  std::vector<Count> counts;
  std::vector<double> a_mps2, y_um;
};
Log sinusoid_log(const BayesModel& m, int samples, double amp_um, double f_hz, std::uint64_t seed) {
  Log l;
  rkse::common::NormalGenerator g(seed);
  const double w = 2 * M_PI * f_hz;
  for (int k = 0; k < samples; ++k) {
    const double t = k * m.step_s, y = 0.3 * m.delta_um + amp_um * std::sin(w * t);
    l.y_um.push_back(y);
    l.counts.push_back(rkse::quantize_count(y, m.delta_um));
    l.a_mps2.push_back(-amp_um / kUm * w * w * std::sin(w * t) - m.accel_sigma_mps2 * g.next());
  }
  return l;
}

double rms(const std::vector<double>& est, const std::vector<double>& truth, std::size_t from) {
  double s = 0;
  for (std::size_t i = from; i < truth.size(); ++i) s += (est[i] - truth[i]) * (est[i] - truth[i]);
  return std::sqrt(s / static_cast<double>(truth.size() - from));
}

// Where the cell never cuts (one huge cell, a Gaussian prior far from its edges) the posterior is
// the Kalman prediction of the linear model: mean and covariance propagated exactly.
TEST(Bayes, WithoutCellInformationItIsTheKalmanPrediction) {
  BayesModel m;
  m.step_s = 1e-4;
  m.delta_um = 1e7;  // the cell: +-5 m
  m.accel_sigma_mps2 = 3;
  m.newest_v_weight = 0.6;
  m.newest_y_weight = 0.22;
  const int K = 300;
  std::vector<Count> counts(K, 0);
  std::vector<double> a(K);
  for (int k = 0; k < K; ++k) a[static_cast<std::size_t>(k)] = 2 + 5 * std::sin(0.05 * k);
  BayesConfig c;
  c.particles = 40000;
  c.seed = 11;
  c.gaussian_prior = true;
  c.prior_y_um = 3;
  c.prior_y_std_um = 2;
  c.prior_v_mean_mps = 0.01;
  c.prior_v_std_mps = 0.002;
  const auto r = run_bayes(m, c, counts, a);

  // Kalman prediction in the tilde coordinates (um, um/s): the prior is on y~_0, v~_0.
  const double h = m.step_s, s2 = (m.accel_sigma_mps2 * kUm) * (m.accel_sigma_mps2 * kUm);
  const double gy = (0.5 + m.newest_v_weight) * h * h, gv = h;
  double my = c.prior_y_um - m.newest_y_weight * h * h * a[0] * kUm;
  double mv = c.prior_v_mean_mps * kUm - m.newest_v_weight * h * a[0] * kUm;
  double pyy = c.prior_y_std_um * c.prior_y_std_um, pyv = 0, pvv = (c.prior_v_std_mps * kUm) * (c.prior_v_std_mps * kUm);
  for (int k = 1; k < K; ++k) {
    const Tilde x = step(m, {my, mv}, a[static_cast<std::size_t>(k - 1)] * kUm);
    my = x.y;
    mv = x.v;
    const double nyy = pyy + 2 * h * pyv + h * h * pvv, nyv = pyv + h * pvv;
    pyy = nyy + gy * gy * s2;
    pyv = nyv + gy * gv * s2;
    pvv = pvv + gv * gv * s2;
  }
  // The newest sample's own reading: y = y~ + w_y h^2 (a + n), v = v~ + w_v h (a + n).
  const double oy = m.newest_y_weight * h * h, ov = m.newest_v_weight * h, aK = a.back() * kUm;
  my += oy * aK;
  mv += ov * aK;
  pyy += oy * oy * s2;
  pyv += oy * ov * s2;
  pvv += ov * ov * s2;

  const double n = static_cast<double>(c.particles);
  EXPECT_NEAR(r.final_mean[0], my, 4 * std::sqrt(pyy / n));
  EXPECT_NEAR(r.final_mean[1] * kUm, mv, 4 * std::sqrt(pvv / n));
  EXPECT_NEAR(r.final_cov[0], pyy, 0.04 * pyy);
  EXPECT_NEAR(r.final_cov[2] * kUm * kUm, pvv, 0.04 * pvv);
  EXPECT_NEAR(r.final_cov[1] * kUm / std::sqrt(pyy * pvv), pyv / std::sqrt(pyy * pvv), 0.03);
  EXPECT_EQ(r.regenerations.size(), 0u);
  EXPECT_EQ(r.empty_samples, 0);
  // The position moved by far more than its spread: the comparison is not vacuous.
  EXPECT_GT(std::fabs(my - c.prior_y_um), 10 * std::sqrt(pyy / n));
}

// On a short log the exact posterior is available by rejection: draw the prior and every noise
// of the model, keep the paths whose cells match every count. E[x_k | counts up to k] from the
// filter agrees with it at several k, with either proposal.
TEST(Bayes, MatchesTheExactPosteriorByRejectionOnAShortLog) {
  BayesModel m;
  m.step_s = 1e-4;
  m.delta_um = 1;
  m.accel_sigma_mps2 = 0.3;
  m.newest_v_weight = 1;
  m.newest_y_weight = 0.5;
  const int K = 16;
  const double V = 0.005;  // prior |v| <= 0.5 um per sample
  // The data: a path at 0.3 um per sample with a small deceleration.
  std::vector<Count> counts;
  std::vector<double> a;
  for (int k = 0; k < K; ++k) {
    const double t = k * m.step_s, y = 0.2 + 3000 * t - 0.5 * 2e5 * t * t;  // um; a = -0.2 m/s^2
    counts.push_back(rkse::quantize_count(y, m.delta_um));
    a.push_back(-0.2 + 0.1 * std::cos(0.7 * k));
  }
  ASSERT_GE(counts.back() - counts.front(), 4);  // several crossings

  const std::vector<int> at = {3, 8, 12, K - 1};
  std::vector<double> sy(at.size(), 0), syy(at.size(), 0), sv(at.size(), 0), svv(at.size(), 0);
  std::vector<double> acc(at.size(), 0);
  rkse::common::NormalGenerator g(2024);
  const double h = m.step_s, sig = m.accel_sigma_mps2 * kUm;
  auto o = [&](int k) { return m.newest_y_weight * h * h * a[static_cast<std::size_t>(k)] * kUm; };
  auto ov = [&](int k) { return m.newest_v_weight * h * a[static_cast<std::size_t>(k)] * kUm; };
  auto inside = [&](double y, int k) { return rkse::quantize_count(y, m.delta_um) == counts[static_cast<std::size_t>(k)]; };
  const int draws = 10000000;
  for (int d = 0; d < draws; ++d) {
    // The prior as the filter's: y_0 uniform in the cell, v_0 uniform in [-V, V].
    const double c0 = static_cast<double>(counts[0]) * m.delta_um;
    Tilde x{c0 + (g.engine().uniform() - 0.5) * m.delta_um - o(0), V * kUm * (2 * g.engine().uniform() - 1) - ov(0)};
    std::size_t j = 0;
    for (int k = 0; k <= at.back(); ++k) {
      if (k > 0) x = step(m, x, a[static_cast<std::size_t>(k - 1)] * kUm + sig * g.next());
      if (!inside(x.y + o(k), k)) break;
      if (k == at[j]) {
        const double y = x.y + o(k);
        sy[j] += y;
        syy[j] += y * y;
        sv[j] += x.v + ov(k);
        svv[j] += (x.v + ov(k)) * (x.v + ov(k));
        acc[j] += 1;
        ++j;
      }
    }
  }
  for (const auto prop : {BayesConfig::Proposal::adaptive, BayesConfig::Proposal::bootstrap}) {
    BayesConfig c;
    c.particles = 1 << 16;
    c.seed = 5;
    c.prior_v_mps = V;
    c.proposal = prop;
    const auto r = run_bayes(m, c, counts, a);
    for (std::size_t j = 0; j < at.size(); ++j) {
      ASSERT_GT(acc[j], 2000) << "k = " << at[j];
      const double mean = sy[j] / acc[j], var = syy[j] / acc[j] - mean * mean;
      const double vmean = sv[j] / acc[j], vvar = svv[j] / acc[j] - vmean * vmean;
      // 4 standard errors of both: the rejection's accepted draws, the filter's (ESS >= N/8).
      const double se = 4 * (1 / std::sqrt(acc[j]) + 1 / std::sqrt(static_cast<double>(c.particles) / 8));
      EXPECT_NEAR(r.y_um[static_cast<std::size_t>(at[j])], mean, se * std::sqrt(var)) << "k = " << at[j] << ", posterior std " << std::sqrt(var);
      EXPECT_NEAR(r.v_mps[static_cast<std::size_t>(at[j])] * kUm, vmean, se * std::sqrt(vvar)) << "k = " << at[j];
    }
  }
}

// On a fixed log the RMS settles as the particle count grows (< 2 % from 4096 to 16384), the
// smoother is at least as good as the filter, and the filter is far better than the bare count.
TEST(Bayes, ConvergesInTheParticleCountOnAFixedLog) {
  BayesModel m;
  m.step_s = 50e-6;
  m.delta_um = 1;
  m.accel_sigma_mps2 = 0.5;
  const Log l = sinusoid_log(m, 4000, 12, 25, 3);
  std::vector<double> r;
  std::vector<double> q;
  for (std::size_t i = 0; i < l.counts.size(); ++i) q.push_back(static_cast<double>(l.counts[i]) * m.delta_um);
  const std::size_t from = 400;
  BayesConfig c;
  c.seed = 9;
  c.lags_s = {2e-3};
  double smooth_rms = 0;
  for (std::int64_t n : {256, 4096, 16384}) {
    c.particles = n;
    const auto run = run_bayes(m, c, l.counts, l.a_mps2);
    r.push_back(rms(run.y_um, l.y_um, from));
    smooth_rms = rms(run.smooth_y_um[0], l.y_um, from);
  }
  EXPECT_LT(std::fabs(r[2] - r[1]) / r[2], 0.02) << r[1] << " " << r[2];
  EXPECT_LT(r[2], 0.5 * rms(q, l.y_um, from));
  EXPECT_LE(smooth_rms, r[2] * 1.01);
}

TEST(Bayes, DeterministicForASeed) {
  BayesModel m;
  m.step_s = 50e-6;
  m.delta_um = 1;
  m.accel_sigma_mps2 = 0.5;
  const Log l = sinusoid_log(m, 1500, 8, 30, 4);
  BayesConfig c;
  c.particles = 2000;
  c.seed = 3;
  c.lags_s = {1e-3};
  const auto a = run_bayes(m, c, l.counts, l.a_mps2), b = run_bayes(m, c, l.counts, l.a_mps2);
  EXPECT_EQ(a.y_um, b.y_um);
  EXPECT_EQ(a.smooth_y_um, b.smooth_y_um);
  c.seed = 4;
  const auto d = run_bayes(m, c, l.counts, l.a_mps2);
  EXPECT_NE(a.y_um, d.y_um);
}

TEST(Bayes, BadInputNamesTheField) {
  const BayesModel good;
  const std::vector<Count> counts(10, 0);
  const std::vector<double> a(10, 0.0);
  auto expect_bad = [&](const BayesModel& m, const BayesConfig& c, const std::vector<Count>& cs, const std::vector<double>& as,
                        const std::string& field) {
    try {
      run_bayes(m, c, cs, as);
      ADD_FAILURE() << field << ": accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  BayesModel m = good;
  m.step_s = 0;
  expect_bad(m, {}, counts, a, "step_s");
  m = good;
  m.delta_um = NAN;
  expect_bad(m, {}, counts, a, "delta_um");
  m = good;
  m.accel_sigma_mps2 = -1;
  expect_bad(m, {}, counts, a, "accel_sigma_mps2");
  m = good;
  m.newest_v_weight = 0.2;
  expect_bad(m, {}, counts, a, "newest_v_weight");
  m = good;
  m.newest_y_weight = 0.7;
  expect_bad(m, {}, counts, a, "newest_y_weight");
  BayesConfig c;
  c.particles = 0;
  expect_bad(good, c, counts, a, "particles");
  c = {};
  c.prior_v_mps = INFINITY;
  expect_bad(good, c, counts, a, "prior_v_mps");
  c = {};
  c.sub_block_s = 0;
  expect_bad(good, c, counts, a, "sub_block_s");
  c = {};
  c.checkpoint_s = -1;
  expect_bad(good, c, counts, a, "checkpoint_s");
  c = {};
  c.resample_fraction = 2;
  expect_bad(good, c, counts, a, "resample_fraction");
  c = {};
  c.pin_ratio = 0;
  expect_bad(good, c, counts, a, "pin_ratio");
  c = {};
  c.lags_s = {1e-3, -1};
  expect_bad(good, c, counts, a, "lag");
  expect_bad(good, {}, counts, std::vector<double>(9, 0.0), "same length");
  std::vector<double> an = a;
  an[3] = NAN;
  expect_bad(good, {}, counts, an, "a_m");
  EXPECT_THROW(rkse::estimators::bayes_model(1e-4, 1, 1, -1), std::invalid_argument);
}

// The model's weights (bayes_model): held at the newest sample when the force is updated no
// faster than the samples, linear for a continuous acceleration, and in between for a PID of
// 50 us sampled at 4 kHz (checked against a direct integration of the staircase).
TEST(Bayes, ModelWeightsFromTheControlPeriod) {
  const auto held = rkse::estimators::bayes_model(1e-6, 10, 2.7, 50e-6);
  EXPECT_DOUBLE_EQ(held.newest_v_weight, 1);
  EXPECT_DOUBLE_EQ(held.newest_y_weight, 0.5);
  const auto lin = rkse::estimators::bayes_model(1e-6, 10, 2.7, 0);
  EXPECT_DOUBLE_EQ(lin.newest_v_weight, 0.5);
  EXPECT_DOUBLE_EQ(lin.newest_y_weight, 1.0 / 6);
  // 4 kHz, PID every 50 us: 5 segments per interval; the newest (the one before t_k) has weight 1,
  // the older ones on the line between the centres of the two read segments.
  const auto mid = rkse::estimators::bayes_model(250e-6, 1, 1, 50e-6);
  double wv = 0, wy = 0;
  const int S = 5;
  for (int s = 0; s < S; ++s) {  // segment s covers [s, s+1) of [0, 5]; read: centres -0.5 and 4.5
    const double f = (s + 0.5 + 0.5) / S;
    wv += f / S;
    wy += f * (S - (s + 0.5)) / (S * S);
  }
  EXPECT_NEAR(mid.newest_v_weight, wv, 1e-12);
  EXPECT_NEAR(mid.newest_y_weight, wy, 1e-12);
  EXPECT_NEAR(mid.newest_v_weight, 0.6, 1e-12);
}

}  // namespace
