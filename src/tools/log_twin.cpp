#include "rkse/tools/log_twin.hpp"
#include "rkse/constants.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <unsupported/Eigen/FFT>

#include "rkse/common/random.hpp"
#include "rkse/design/guard.hpp"
#include "rkse/io/errors.hpp"
#include "rkse/quantizer.hpp"
#include "rkse/tools/replay.hpp"

namespace rkse::tools {

namespace {

// The band where the encoder sees the accelerometer's error: the real residual's spectrum at least
// kSeenRatio times the quantisation's, octave-smoothed, from the lowest frequency up.
constexpr double kSeenRatio = 10;
constexpr int kQuantisationOffsets = 4;  // grid offsets of the twin's own quantisation spectrum
constexpr double kMaxLagS = 10e-3;       // a lag or a scale error beyond these is not identified
constexpr double kMaxScale = 0.1;
constexpr std::uint32_t kSurrogateStream = 32;  // the generator's streams of the surrogates

using Vec = Eigen::VectorXd;

// Position (um) of the held input a (m/s^2) from rest at 0, and the velocity term's regressor
// k_y * integral of a (um/s): p(k+1) = p + k_y (v h + a h^2 / 2), v(k+1) = v + a h.
void integrate(const std::vector<double>& a, double h, double ky, Vec& p, Vec& v) {
  const Eigen::Index n = static_cast<Eigen::Index>(a.size());
  p.resize(n);
  v.resize(n);
  double pp = 0, vv = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    p(k) = pp;
    v(k) = ky * vv;
    if (k + 1 < n) {
      pp += ky * (vv * h + 0.5 * a[static_cast<std::size_t>(k)] * h * h);
      vv += a[static_cast<std::size_t>(k)] * h;
    }
  }
}

// x minus its least-squares line over t.
Vec detrend_linear(const Vec& x, const Vec& t) {
  Eigen::MatrixXd A(x.size(), 2);
  A.col(0).setOnes();
  A.col(1) = t;
  const Vec c = A.colPivHouseholderQr().solve(x);
  return x - A * c;
}

// Welch's one-sided PSD of x (units^2 per Hz): Hann segments of `nseg` samples, half overlap.
Vec welch(const Vec& x, double h, Eigen::Index nseg) {
  Eigen::FFT<double> fft;
  const Eigen::Index bins = nseg / 2 + 1;
  Vec acc = Vec::Zero(bins);
  std::vector<double> w(static_cast<std::size_t>(nseg)), seg(static_cast<std::size_t>(nseg));
  double wsum = 0;
  for (Eigen::Index i = 0; i < nseg; ++i) {
    w[static_cast<std::size_t>(i)] = 0.5 - 0.5 * std::cos(2 * kPi * static_cast<double>(i) / static_cast<double>(nseg - 1));
    wsum += w[static_cast<std::size_t>(i)] * w[static_cast<std::size_t>(i)];
  }
  int count = 0;
  std::vector<std::complex<double>> spec;
  for (Eigen::Index s = 0; s + nseg <= x.size(); s += nseg / 2) {
    const double mean = x.segment(s, nseg).mean();
    for (Eigen::Index i = 0; i < nseg; ++i)
      seg[static_cast<std::size_t>(i)] = (x(s + i) - mean) * w[static_cast<std::size_t>(i)];
    fft.fwd(spec, seg);
    for (Eigen::Index b = 0; b < bins; ++b) acc(b) += std::norm(spec[static_cast<std::size_t>(b)]);
    ++count;
  }
  // One-sided: twice the two-sided density except at 0 and Nyquist.
  Vec psd = acc / (static_cast<double>(count) * wsum / h);
  psd.segment(1, bins - 2) *= 2;
  return psd;
}

// Zero-phase second-order Butterworth low-pass of corner f (forward and backward: the same on
// every signal, so that their relative timing is kept), started at the first and last values.
std::vector<double> filtfilt(const std::vector<double>& x, double f_hz, double h) {
  const double k = std::tan(kPi * f_hz * h), q = std::sqrt(2.0);
  const double norm = 1 / (1 + q * k + k * k);
  const double b0 = k * k * norm, b1 = 2 * b0, b2 = b0, a1 = 2 * (k * k - 1) * norm, a2 = (1 - q * k + k * k) * norm;
  auto pass = [&](std::vector<double>& v) {
    double x1 = v.front(), x2 = v.front(), y1 = v.front(), y2 = v.front();
    for (double& s : v) {
      const double y = b0 * s + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
      x2 = x1;
      x1 = s;
      y2 = y1;
      y1 = y;
      s = y;
    }
  };
  std::vector<double> y = x;
  pass(y);
  std::reverse(y.begin(), y.end());
  pass(y);
  std::reverse(y.begin(), y.end());
  return y;
}

// First-order causal low-pass x -> y, y(k) = alpha y(k-1) + (1 - alpha) x(k), alpha = exp(-h / lag):
// the accelerometer's own filter as the model has it (lag 0: none).
void lag_filter(const std::vector<double>& x, double lag_s, double h, std::vector<double>& y) {
  y.resize(x.size());
  const double alpha = lag_s > 0 ? std::exp(-h / lag_s) : 0.0;
  double s = x.empty() ? 0.0 : x[0];
  for (std::size_t k = 0; k < x.size(); ++k) {
    s = alpha * s + (1 - alpha) * x[k];
    y[k] = s;
  }
}

// The accelerometer's filter, scale error and bias against the motion the encoder shows
// (docs/estimators.md "Tuning"): a_m = (1 + s) LPF_lag(a) + b, the encoder's acceleration (its
// second difference) and a_m low-passed alike (zero phase, at f_lp), lag the best of a grid (0: no
// filter) and (s, b) by least squares. Fitted only where the motion shows (R^2 at least kMinR2),
// a filter only where it explains kLagGain more of the rest than none, a scale error only where
// the fit is close (R^2 at least kScaleR2). Two smoothing corners (the motion's band is not known):
// the fit with the larger R^2.
constexpr double kMinR2 = 0.3, kScaleR2 = 0.9, kLagGain = 0.02;
void fit_structure(const std::vector<io::Sample>& rows, double h, double ky, AccelErrorModel& m) {
  const std::size_t n = rows.size();
  std::vector<double> y(n), a(n);
  for (std::size_t k = 0; k < n; ++k) {
    y[k] = rows[k].y_q_um - rows[0].y_q_um;
    a[k] = rows[k].a_m_mps2;
  }
  struct Fit {
    double sse = std::numeric_limits<double>::infinity(), c0 = 0, c1 = 0, r2 = 0, lag = 0;
  };
  Fit chosen;
  chosen.r2 = -1;
  for (double f_lp : {50.0, 200.0}) {
    f_lp = std::min(f_lp, 0.05 / h);
    const std::vector<double> yf = filtfilt(y, f_lp, h), af = filtfilt(a, f_lp, h);
    // The encoder's acceleration at t_k (held from t_k, as a_m is).
    std::vector<double> ae(n, 0.0);
    for (std::size_t k = 1; k + 1 < n; ++k) ae[k] = (yf[k + 1] - 2 * yf[k] + yf[k - 1]) / (ky * h * h);
    const std::size_t edge = std::min(n / 4, static_cast<std::size_t>(std::ceil(3 / (f_lp * h))) + 2);
    if (n < 2 * edge + 16) continue;
    std::vector<double> x;
    auto fit = [&](double lag) {
      lag_filter(ae, lag, h, x);
      double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0, cnt = 0;
      for (std::size_t k = edge; k + edge < n; ++k) {
        sx += x[k];
        sy += af[k];
        sxx += x[k] * x[k];
        sxy += x[k] * af[k];
        syy += af[k] * af[k];
        cnt += 1;
      }
      Fit f;
      f.lag = lag;
      const double cxx = sxx - sx * sx / cnt, cxy = sxy - sx * sy / cnt, cyy = syy - sy * sy / cnt;
      if (!(cxx > 0) || !(cyy > 0)) return f;
      f.c1 = cxy / cxx;
      f.c0 = (sy - f.c1 * sx) / cnt;
      f.sse = std::max(0.0, cyy - f.c1 * cxy);
      f.r2 = 1 - f.sse / cyy;
      return f;
    };
    const Fit f0 = fit(0);
    Fit best = f0;
    for (int j = 0; j <= 40; ++j) {  // lags from h to kMaxLagS, log-spaced
      const double lag = h * std::pow(kMaxLagS / h, j / 40.0);
      const Fit f = fit(lag);
      if (f.sse < best.sse) best = f;
    }
    if (!(best.sse < (1 - kLagGain) * f0.sse)) best = f0;
    if (best.r2 > chosen.r2) chosen = best;
  }
  if (chosen.r2 < kMinR2) return;  // the motion does not show against the noise: nothing fitted
  m.lag_s = chosen.lag;
  if (chosen.r2 >= kScaleR2 && std::fabs(chosen.c1 - 1) < kMaxScale) m.scale_error = chosen.c1 - 1;
  m.bias_mps2 = chosen.c0;
}

}  // namespace

double AccelErrorModel::noise_std_mps2() const {
  double s = 0;
  for (std::size_t i = 1; i < freq_hz.size(); ++i) s += 0.5 * (psd[i] + psd[i - 1]) * (freq_hz[i] - freq_hz[i - 1]);
  return std::sqrt(std::max(0.0, s));
}

LogTwin identify_twin(const LoadedLog& log) {
  const std::vector<io::Sample>& rows = log.rows;
  const std::size_t n = rows.size();
  if (n < 64) throw io::InputError("--input: " + std::to_string(n) + " rows: too few to identify the sensors (at least 64)");
  LogTwin tw;
  tw.resolution_um = log.scales.resolution_um;
  tw.step_s = log.scales.step_s;
  tw.ky = log.scales.ky;
  const double h = tw.step_s, delta = tw.resolution_um, ky = tw.ky;
  const AccelNoise white = estimate_accel_noise(rows, false);
  AccelErrorModel& m = tw.accel;
  m.white_std_mps2 = white.sigma_mps2;
  m.adc_step_mps2 = white.adc_step_mps2;
  for (std::size_t k = 1; k < n; ++k) tw.transitions += rows[k].count != rows[k - 1].count;

  // (1) The structure: the sensor's filter (lag), scale error and bias against the encoder's motion.
  fit_structure(rows, h, ky, m);
  // (2) The trajectory: the steady-state RTS smoother of the guard's reference filter (the
  // kinematic Kalman filter for the white noise, at least 10 Hz), forward and back over the log, fed
  // the acceleration with the structure taken out (the sensor's filter inverted: a lagging a_m
  // would pull the smoothed positions off the encoder's by the lag times the speed).
  std::vector<double> a_in(n);
  {
    const double alpha = m.lag_s > 0 ? std::exp(-h / m.lag_s) : 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const double f = (rows[k].a_m_mps2 - m.bias_mps2) / (1 + m.scale_error);
      const double prev = k > 0 ? (rows[k - 1].a_m_mps2 - m.bias_mps2) / (1 + m.scale_error) : f;
      a_in[k] = (f - alpha * prev) / (1 - alpha);  // the point sample the filter saw at t_k
    }
    // the held input over [t_k, t_k+1) is the mean of the point samples at its ends
    for (std::size_t k = 0; k + 1 < n; ++k) a_in[k] = 0.5 * (a_in[k] + a_in[k + 1]);
  }
  std::vector<io::Sample> in_rows = rows;
  for (std::size_t k = 0; k < n; ++k) in_rows[k].a_m_mps2 = a_in[k];
  design::GuardSpec gs;
  gs.accel_noise_mps2 = estimate_accel_noise(in_rows, false).sigma_mps2;
  const design::KalmanDesign kd = design::guard_reference(gs, delta, h, ky);
  const Eigen::Matrix2d phi = kd.phi.topLeftCorner(2, 2);
  const Eigen::Vector2d gam = kd.gamma.head(2), kg = kd.k.head(2);
  const Eigen::Matrix2d smooth_gain = kd.p_post.topLeftCorner(2, 2) * phi.transpose() * kd.p_prior.topLeftCorner(2, 2).inverse();
  const double y0 = rows[0].y_q_um;  // positions relative to the first reading (um), velocity um/s
  std::vector<Eigen::Vector2d> xf(n), xp(n);
  Eigen::Vector2d x(0, ky * log.start.initial_v_mps);
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) x = phi * x + gam * (ky * a_in[k - 1]);
    xp[k] = x;
    x += kg * ((rows[k].y_q_um - y0) - x(0));
    xf[k] = x;
  }
  std::vector<Eigen::Vector2d> xs = xf;
  for (std::size_t k = n - 1; k-- > 0;) xs[k] = xf[k] + smooth_gain * (xs[k + 1] - xp[k + 1]);
  // Its acceleration, held per period, and the trajectory integrated from it (consistent with it
  // exactly: the surrogates' truth).
  tw.t_s.resize(n);
  tw.y_um.resize(n);
  tw.v_mps.resize(n);
  tw.a_mps2.assign(n, 0.0);
  for (std::size_t k = 0; k + 1 < n; ++k) tw.a_mps2[k] = (xs[k + 1](1) - xs[k](1)) / (ky * h);
  double py = y0 + xs[0](0), pv = xs[0](1) / ky;
  for (std::size_t k = 0; k < n; ++k) {
    tw.t_s[k] = rows[k].t_s;
    tw.y_um[k] = py;
    tw.v_mps[k] = pv;
    py += ky * (pv * h + 0.5 * tw.a_mps2[k] * h * h);
    pv += tw.a_mps2[k] * h;
  }

  std::vector<double> am(n);
  Vec t(static_cast<Eigen::Index>(n)), yq(static_cast<Eigen::Index>(n));
  for (std::size_t k = 0; k < n; ++k) {
    am[k] = rows[k].a_m_mps2;
    t(static_cast<Eigen::Index>(k)) = rows[k].t_s - rows[0].t_s;
    yq(static_cast<Eigen::Index>(k)) = rows[k].y_q_um - y0;
  }
  // The residual in position: y_q less the double integral of a_m with the structure taken out
  // (a_m = (1 + s)(a - lag da/dt) + b to first order: P(a_m) = (1 + s) P(a) - lag V(a) + b k_y t^2/2).
  Vec P, V;
  integrate(am, h, ky, P, V);
  const Vec D = yq - P;
  // (3) The rest: the residual's spectrum less the quantisation's, through the double integrator.
  const Vec Dres = detrend_linear(
      D - (-m.scale_error * P + m.lag_s * V - 0.5 * m.bias_mps2 * ky * t.cwiseProduct(t)), t);
  Eigen::Index nseg = 16;
  while (2 * nseg <= static_cast<Eigen::Index>(n) / 2) nseg *= 2;
  const Vec Sr = welch(Dres, h, nseg);
  Vec Sq = Vec::Zero(Sr.size());
  for (int i = 0; i < kQuantisationOffsets; ++i) {
    const double off = ((i + 0.5) / kQuantisationOffsets - 0.5) * delta;
    Vec e(static_cast<Eigen::Index>(n));
    for (std::size_t k = 0; k < n; ++k) {
      const double y = tw.y_um[k] + off;
      e(static_cast<Eigen::Index>(k)) = count_to_position(quantize_count(y, delta), delta) - y;
    }
    Sq += welch(detrend_linear(e, t), h, nseg) / kQuantisationOffsets;
  }
  const Eigen::Index bins = Sr.size();
  const double floor = 2 * m.white_std_mps2 * m.white_std_mps2 * h;  // one-sided density of the white part
  // Above the band the encoder sees, the noise's level from a_m alone: the robust second
  // differences of a_m averaged over blocks of m samples give the density near 1 / (4 m h) (a
  // filtered sensor's noise is coloured: less at the top of the band than within it; a sensor read
  // at its own slower rate repeats its values). The level at a frequency is the nearest scale's.
  std::vector<std::pair<double, double>> scales;  // (frequency, one-sided density)
  for (std::size_t blk = 1; blk * 8 <= n / 16; blk *= 2) {
    std::vector<io::Sample> avg(n / blk);
    for (std::size_t i = 0; i < avg.size(); ++i) {
      double sum = 0;
      for (std::size_t j = 0; j < blk; ++j) sum += rows[i * blk + j].a_m_mps2;
      avg[i].a_m_mps2 = sum / static_cast<double>(blk);
    }
    const double sd = estimate_accel_noise(avg, false).sigma_mps2;
    scales.emplace_back(1 / (4 * static_cast<double>(blk) * h), 2 * sd * sd * static_cast<double>(blk) * h);
  }
  auto level_above_band = [&](double f) {
    double best = floor, dist = std::numeric_limits<double>::infinity();
    for (const auto& [fs, d] : scales)
      if (std::fabs(std::log(f / fs)) < dist) {
        dist = std::fabs(std::log(f / fs));
        best = std::max(floor, d);
      }
    return best;
  };
  m.freq_hz.resize(static_cast<std::size_t>(bins));
  m.psd.assign(static_cast<std::size_t>(bins), floor);
  m.band_hz = 0;
  bool seen = true;
  for (Eigen::Index b = 1; b < bins; ++b) {
    const double f = static_cast<double>(b) / (static_cast<double>(nseg) * h);
    m.freq_hz[static_cast<std::size_t>(b)] = f;
    m.psd[static_cast<std::size_t>(b)] = level_above_band(f);
    if (!seen) continue;
    double sr = 0, sq = 0;
    for (Eigen::Index j = 1; j < bins; ++j) {
      const double fj = static_cast<double>(j) / (static_cast<double>(nseg) * h);
      if (fj >= f / std::sqrt(2.0) && fj <= f * std::sqrt(2.0)) {
        sr += Sr(j);
        sq += Sq(j);
      }
    }
    if (!(sr >= kSeenRatio * sq)) {
      seen = false;
      continue;
    }
    m.band_hz = f;
    // |H|^2 of the held double integrator: k_y h^2 (1 + z^-1) / (2 (1 - z^-1)^2) at z = e^{i w h}.
    const std::complex<double> zi = std::polar(1.0, -2 * kPi * f * h);
    const double H2 = std::norm(ky * h * h * 0.5 * (1.0 + zi) / ((1.0 - zi) * (1.0 - zi)));
    const double s = (Sr(b) - Sq(b)) / H2;
    if (std::isfinite(s)) m.psd[static_cast<std::size_t>(b)] = std::max(s, level_above_band(f));
  }
  return tw;
}

std::vector<io::Sample> surrogate_log(const LogTwin& tw, std::uint64_t seed, std::uint64_t index, double edge_resolution_s) {
  const std::size_t n = tw.t_s.size();
  const double h = tw.step_s, delta = tw.resolution_um;
  common::NormalGenerator g(seed, kSurrogateStream + static_cast<std::uint32_t>(index));
  const double offset = (g.engine().uniform() - 0.5) * delta;
  // The noise: white Gaussian shaped to the model's PSD in the frequency domain (one period of n).
  const AccelErrorModel& m = tw.accel;
  std::vector<std::complex<double>> X(n / 2 + 1);
  for (std::size_t b = 1; b < X.size(); ++b) {
    const double f = static_cast<double>(b) / (static_cast<double>(n) * h);
    // the model's PSD at f (linear between its bins; its last value beyond them)
    double s = m.psd.back();
    const auto it = std::lower_bound(m.freq_hz.begin(), m.freq_hz.end(), f);
    if (it != m.freq_hz.end()) {
      const std::size_t j = static_cast<std::size_t>(it - m.freq_hz.begin());
      if (j == 0) s = m.psd[0];
      else s = m.psd[j - 1] + (m.psd[j] - m.psd[j - 1]) * (f - m.freq_hz[j - 1]) / (m.freq_hz[j] - m.freq_hz[j - 1]);
    }
    // E|X_b|^2 = S n / (2 h) gives a one-sided density S for the inverse transform (1/n scaled).
    const double amp = std::sqrt(s * static_cast<double>(n) / (4 * h));
    X[b] = std::complex<double>(amp * g.next(), amp * g.next());
  }
  if (n % 2 == 0) X.back() = std::complex<double>(X.back().real() * std::sqrt(2.0), 0);
  std::vector<double> noise;
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  fft.inv(noise, X, static_cast<Eigen::Index>(n));
  std::vector<io::Sample> rows(n);
  // An ADC step that matters beside the noise (a coarse converter: the values repeat) is kept.
  const bool adc = m.adc_step_mps2 > 0.05 * m.white_std_mps2 && m.adc_step_mps2 > 0;
  const double alpha = m.lag_s > 0 ? std::exp(-h / m.lag_s) : 0.0;
  double lagged = tw.a_mps2.empty() ? 0.0 : tw.a_mps2[0];  // the filter starts settled
  for (std::size_t k = 0; k < n; ++k) {
    io::Sample& r = rows[k];
    r.t_s = tw.t_s[k];
    r.y_true_um = tw.y_um[k] + offset;
    r.v_true_mps = tw.v_mps[k];
    r.count = quantize_count(r.y_true_um, delta);
    r.y_q_um = count_to_position(r.count, delta);
    // The sensor samples the acceleration at t_k (the twin's is the mean over the period from t_k:
    // the point is between the two periods meeting at t_k), through its filter.
    const double point = k > 0 && k + 1 < n ? 0.5 * (tw.a_mps2[k - 1] + tw.a_mps2[k]) : tw.a_mps2[k];
    lagged = alpha * lagged + (1 - alpha) * point;
    double a = (1 + m.scale_error) * lagged + m.bias_mps2 + noise[k];
    if (adc) a = std::round(a / m.adc_step_mps2) * m.adc_step_mps2;
    r.a_m_mps2 = a;
    r.line = k + 2;
    if (edge_resolution_s >= 0 && k > 0) {
      r.t_edge_s = rows[k - 1].t_edge_s;
      if (r.count != rows[k - 1].count) {
        // The latest boundary crossed: between r.count and its neighbour towards the last count.
        const double dir = r.count > rows[k - 1].count ? 1.0 : -1.0;
        const double b = (static_cast<double>(r.count) - 0.5 * dir) * delta;
        const double y0 = rows[k - 1].y_true_um, y1 = r.y_true_um, t0 = rows[k - 1].t_s;
        double te = y1 != y0 ? t0 + (b - y0) / (y1 - y0) * (r.t_s - t0) : r.t_s;
        te = std::min(r.t_s, std::max(t0, te));
        if (edge_resolution_s > 0) te = std::min(r.t_s, std::ceil(te / edge_resolution_s - 1e-9) * edge_resolution_s);
        r.t_edge_s = te;
      }
    }
  }
  return rows;
}

}  // namespace rkse::tools
