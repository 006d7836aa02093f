// The Bayesian reference: see bayes_filter.hpp for the model and the algorithm, docs/estimators.md
// ("The Bayesian reference") for the derivation.
//
// Working coordinates: per piece a reference path R (y~ in um, v~ in um/s) propagated with the
// measured input from the cloud's mean at the piece start, and per particle the deviation in
// scaled form u = ((y~ - R_y) / h, v~ - R_v), both in um/s. One step of the deviation is then
//   u' = [[1, 1], [0, 1]] u + h nu [1, 1],  nu ~ N(0, sigma^2)  (sigma in um/s^2),
// and after j steps its covariance is sigma^2 h^2 A_j with A_j = [[S2(j), S1(j)], [S1(j), j]],
// S1(j) = j (j + 1) / 2, S2(j) = j (j + 1) (2 j + 1) / 6 (sum of (l + 1)^2 and of (l + 1)).
// det A_j = j^2 (j + 1) (j - 1) / 12, and its Cholesky factor is closed-form:
//   l00 = sqrt(S2), l10 = S1 / sqrt(S2), l11 = sqrt(j (j - 1) / (2 (2 j + 1))).
// The bridge: for l < l + i < l + m, E[u_l+i | u_l, u_l+m] = P_i u_l + K_i u_l+m with
//   K_i = A_i (Phi^(m-i))^T A_m^-1,  P_i = Phi^i - K_i Phi^m  (Phi^k = [[1, k], [0, 1]]).
#include "rkse/estimators/bayes_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "rkse/common/random.hpp"

namespace rkse::estimators {

namespace {

constexpr double kUmPerM = 1e6;
constexpr double kStopFraction = 0.1;  // the backbone's piece ends early below this ESS / N

// Sums over l = 0 .. j-1 of (g + l) and (g + l)^2: the noise of step l reaches step j through
// Phi^l (g, 1).
double t1(double j, double g) { return j * g + j * (j - 1) / 2; }
double t2(double j, double g) { return j * g * g + g * j * (j - 1) + (j - 1) * j * (2 * j - 1) / 6; }

struct M2 {
  double a = 0, b = 0, c = 0, d = 0;  // [[a, b], [c, d]]
};
M2 mul(const M2& x, const M2& y) {
  return {x.a * y.a + x.b * y.c, x.a * y.b + x.b * y.d, x.c * y.a + x.d * y.c, x.c * y.b + x.d * y.d};
}
M2 sub(const M2& x, const M2& y) { return {x.a - y.a, x.b - y.b, x.c - y.c, x.d - y.d}; }
M2 a_mat(double j, double g) { return {t2(j, g), t1(j, g), t1(j, g), j}; }
M2 phi(double k) { return {1, k, 0, 1}; }
M2 phi_t(double k) { return {1, 0, k, 1}; }
double a_det(double m) { return m * m * (m + 1) * (m - 1) / 12; }  // det A_m, whatever g
M2 a_inv(double m, double g) {  // m >= 2
  const double det = a_det(m);
  return {m / det, -t1(m, g) / det, -t1(m, g) / det, t2(m, g) / det};
}
/// K_i and P_i of the bridge over m steps (m >= 1, 0 <= i <= m).
void bridge(double i, double m, double g, M2& p, M2& k) {
  if (i <= 0) {
    p = {1, 0, 0, 1};
    k = {};
    return;
  }
  if (i >= m) {
    p = {};
    k = {1, 0, 0, 1};
    return;
  }
  k = mul(mul(a_mat(i, g), phi_t(m - i)), a_inv(m, g));
  p = sub(phi(i), mul(k, phi(m)));
}

/// Lower Cholesky factor of a symmetric 2x2 [[xx, xy], [xy, yy]] that may be singular.
void chol2(double xx, double xy, double yy, double& l00, double& l10, double& l11) {
  l00 = xx > 0 ? std::sqrt(xx) : 0.0;
  l10 = l00 > 0 ? xy / l00 : 0.0;
  const double r = yy - l10 * l10;
  l11 = r > 0 ? std::sqrt(r) : 0.0;
}

/// P(a <= Z < b) for a standard normal Z, accurate in both tails.
double normal_interval(double a, double b) {
  if (!(b > a)) return 0;
  constexpr double r = 0.70710678118654752440;
  if (a >= 0) return 0.5 * (std::erfc(a * r) - std::erfc(b * r));
  if (b <= 0) return 0.5 * (std::erfc(-b * r) - std::erfc(-a * r));
  return 1 - 0.5 * (std::erfc(b * r) + std::erfc(-a * r));
}

double uniform_open(common::NormalGenerator& g) { return 1.0 - g.engine().uniform(); }  // (0, 1]

/// Z | a <= Z < b for 0 <= a < b (Robert 1995: a uniform or an exponential proposal).
double truncated_right(double a, double b, common::NormalGenerator& g) {
  const double lam = 0.5 * (a + std::sqrt(a * a + 4));
  const bool uniform = b - a < std::exp(0.5 + a * (a - lam) / 2) / lam;
  for (int it = 0; it < 10000; ++it) {
    if (uniform) {
      const double z = a + (b - a) * g.engine().uniform();
      if (g.engine().uniform() <= std::exp((a * a - z * z) / 2)) return z;
    } else {
      const double z = a - common::portable_log_positive(uniform_open(g)) / lam;
      if (z >= b) continue;
      if (g.engine().uniform() <= std::exp(-(z - lam) * (z - lam) / 2)) return z;
    }
  }
  return a;  // (not reached for finite a < b)
}

/// Z | a <= Z < b for a standard normal Z, a < b.
double truncated_normal(double a, double b, common::NormalGenerator& g) {
  if (a >= 0) return truncated_right(a, b, g);
  if (b <= 0) return -truncated_right(-b, -a, g);
  if (b - a >= 2.5) {
    for (int it = 0; it < 10000; ++it) {
      const double z = g.next();
      if (z >= a && z < b) return z;
    }
    return 0;
  }
  for (int it = 0; it < 10000; ++it) {
    const double z = a + (b - a) * g.engine().uniform();
    if (g.engine().uniform() <= std::exp(-z * z / 2)) return z;
  }
  return 0;
}

/// The bridge's coefficients over a sub-block of m steps, sample by sample (i = 0 .. m), the
/// bounds of its bend and the Cholesky factor of A_m.
struct SubBlock {
  int m = 0;
  std::vector<double> pya, pyb, kya, kyb, pva, pvb, kva, kvb;
  double beta1 = 0, beta2 = 0;  // max |K_i[0][0] - i/m|, max |K_i[0][1]|
  double l00 = 0, l10 = 0, l11 = 0;
};

SubBlock make_sub_block(int m, double g) {
  SubBlock t;
  t.m = m;
  const auto n = static_cast<std::size_t>(m) + 1;
  for (auto* v : {&t.pya, &t.pyb, &t.kya, &t.kyb, &t.pva, &t.pvb, &t.kva, &t.kvb}) v->assign(n, 0.0);
  const double md = m;
  for (int i = 0; i <= m; ++i) {
    M2 p, k;
    bridge(i, md, g, p, k);
    const auto j = static_cast<std::size_t>(i);
    t.pya[j] = p.a, t.pyb[j] = p.b, t.pva[j] = p.c, t.pvb[j] = p.d;
    t.kya[j] = k.a, t.kyb[j] = k.b, t.kva[j] = k.c, t.kvb[j] = k.d;
    t.beta1 = std::max(t.beta1, std::fabs(k.a - i / md));
    t.beta2 = std::max(t.beta2, std::fabs(k.b));
  }
  t.l00 = std::sqrt(t2(md, g));
  t.l10 = t1(md, g) / t.l00;
  t.l11 = std::sqrt(a_det(md) / t2(md, g));
  return t;
}

struct Cloud {
  std::vector<double> uy, uv, w;
  void resize(std::size_t n) {
    uy.resize(n);
    uv.resize(n);
    w.resize(n);
  }
};

// Weighted moments of a cloud (scaled deviations).
struct Moments {
  double sw = 0, sw2 = 0, my = 0, mv = 0, cyy = 0, cyv = 0, cvv = 0;
  double ess() const { return sw2 > 0 ? sw * sw / sw2 : 0.0; }
};

Moments moments(const Cloud& c) {
  Moments mo;
  const std::size_t n = c.w.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double w = c.w[i];
    if (w <= 0) continue;
    mo.sw += w;
    mo.sw2 += w * w;
    mo.my += w * c.uy[i];
    mo.mv += w * c.uv[i];
  }
  if (!(mo.sw > 0)) return mo;
  mo.my /= mo.sw;
  mo.mv /= mo.sw;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = c.w[i];
    if (w <= 0) continue;
    const double dy = c.uy[i] - mo.my, dv = c.uv[i] - mo.mv;
    mo.cyy += w * dy * dy;
    mo.cyv += w * dy * dv;
    mo.cvv += w * dv * dv;
  }
  mo.cyy /= mo.sw;
  mo.cyv /= mo.sw;
  mo.cvv /= mo.sw;
  return mo;
}

// One piece of the smoother's memory: the cloud it started from, the cloud at its end, the end
// weights and the parents of the resampling at its end.
struct Stored {
  std::int64_t s = 0, b = 0;
  std::vector<float> sy, sv, ey, ev, w;
  std::vector<std::int32_t> parent;
  std::vector<bool> done;  // per lag
};

class Filter {
 public:
  Filter(const BayesModel& m, const BayesConfig& c, const std::vector<Count>& counts, const std::vector<double>& a)
      : m_(m), c_(c), counts_(counts), rng_(c.seed) {
    k_ = static_cast<std::int64_t>(counts.size());
    h_ = m.step_s;
    sig_ = m.accel_sigma_mps2 * kUmPerM;
    gam_ = 0.5 + m.newest_v_weight;
    gy_ = gam_ * h_ * h_;
    n_ = static_cast<std::size_t>(c.particles);
    n_sub_ = std::max<std::int64_t>(1, std::llround(c.sub_block_s / h_));
    n_ck_ = std::max<std::int64_t>(1, std::llround(c.checkpoint_s / h_));
    n_min_ = std::min<double>(8, static_cast<double>(n_) / 8);
    const auto K = static_cast<std::size_t>(k_);
    a_.resize(K);
    o_.resize(K);
    lo_.resize(K);
    hi_.resize(K);
    ry_.assign(K, 0);
    rv_.assign(K, 0);
    c0_ = counts.empty() ? 0 : counts[0];
    for (std::size_t k = 0; k < K; ++k) {
      a_[k] = a[k] * kUmPerM;
      o_[k] = m.newest_y_weight * h_ * h_ * a_[k];
      const double cell = static_cast<double>(counts[k] - c0_) * m.delta_um;
      lo_[k] = cell - 0.5 * m.delta_um - o_[k];
      hi_[k] = cell + 0.5 * m.delta_um - o_[k];
    }
    out_.y_um.assign(K, 0);
    out_.v_mps.assign(K, 0);
    lags_ = c.lags_s;
    out_.smooth_y_um.assign(lags_.size(), {});
    out_.smooth_v_mps.assign(lags_.size(), {});
    buckets_.assign(static_cast<std::size_t>(n_sub_ + 1) * 5, 0.0);
    for (Cloud* cl : {&cl_, &nx_, &sh_, &tmp_}) cl->resize(n_);
    ey_.resize(n_);
    ev_.resize(n_);
    nu_.resize(n_);
  }

  BayesRun run() {
    if (k_ == 0) return out_;
    init_prior();
    for (std::size_t q = 0; q < lags_.size(); ++q) {
      out_.smooth_y_um[q] = out_.y_um;  // sample 0 (and anything not smoothed) = the filter
      out_.smooth_v_mps[q] = out_.v_mps;
    }
    // Pieces: from s to the next count change e (or the last sample), split evenly into pieces
    // of at most checkpoint_s (the last one, which ends at the crossing, as long as possible).
    std::int64_t s = 0, e = 0;
    while (s < k_ - 1) {
      if (e <= s) {
        e = s + 1;
        while (e < k_ - 1 && counts_[idx(e)] == counts_[idx(s)]) ++e;
      }
      const std::int64_t len = e - s, pieces = (len + n_ck_ - 1) / n_ck_;
      s = piece(s, s + (len + pieces - 1) / pieces);
    }
    if (!lags_.empty()) sweep(true);
    final_moments();
    return out_;
  }

 private:
  std::size_t idx(std::int64_t k) const { return static_cast<std::size_t>(k); }
  double refy(std::int64_t k) const { return k == ps_ ? rys_ : ry_[idx(k)]; }
  double refv(std::int64_t k) const { return k == ps_ ? rvs_ : rv_[idx(k)]; }
  double vo(std::int64_t k) const { return m_.newest_v_weight * h_ * a_[idx(k)]; }  // v = v~ + this
  bool change_at(std::int64_t b) const { return b > 0 && counts_[idx(b)] != counts_[idx(b - 1)]; }

  const SubBlock& table(int m) {
    if (tables_.size() <= static_cast<std::size_t>(m)) tables_.resize(static_cast<std::size_t>(m) + 1);
    SubBlock& t = tables_[static_cast<std::size_t>(m)];
    if (t.m != m) t = make_sub_block(m, gam_);
    return t;
  }

  void init_prior() {
    const double vmax = c_.prior_v_mps * kUmPerM;
    double my = 0, mv = 0;
    for (std::size_t i = 0; i < n_; ++i) {
      double y, v;
      if (c_.gaussian_prior) {
        y = c_.prior_y_um - static_cast<double>(c0_) * m_.delta_um + c_.prior_y_std_um * rng_.next() - o_[0];
        v = (c_.prior_v_mean_mps + c_.prior_v_std_mps * rng_.next()) * kUmPerM - vo(0);
      } else {
        y = lo_[0] + (hi_[0] - lo_[0]) * rng_.engine().uniform();  // y~_0 = y_0 - o_0, y_0 in the cell
        v = vmax * (2 * rng_.engine().uniform() - 1) - vo(0);
      }
      cl_.uy[i] = y;
      cl_.uv[i] = v;
      cl_.w[i] = 1;
      my += y;
      mv += v;
    }
    my /= static_cast<double>(n_);
    mv /= static_cast<double>(n_);
    ry_[0] = rys_ = my;
    rv_[0] = rvs_ = mv;
    ps_ = 0;
    for (std::size_t i = 0; i < n_; ++i) {
      cl_.uy[i] = (cl_.uy[i] - my) / h_;
      cl_.uv[i] -= mv;
    }
    mo_ = moments(cl_);
    write_output(0, 0, 0, 1);
  }

  void write_output(std::int64_t k, double uy, double uv, double sw) {
    const std::size_t j = idx(k);
    if (!(sw > 0)) {
      uy = uv = 0;
      ++out_.empty_samples;
    }
    out_.y_um[j] = static_cast<double>(c0_) * m_.delta_um + refy(k) + h_ * uy + o_[j];
    out_.v_mps[j] = (refv(k) + uv + vo(k)) / kUmPerM;
  }

  // Per sub-block [l, l+m]: the cell bounds over its samples l+1 .. l+mi (lmax, umin), and the
  // reference R_y split into a parabola through its ends with the sub-block's mean acceleration
  // (curvature c per sample^2) and a remainder bounded by rho (the measured a_m's wiggle).
  struct Bounds {
    double lmax = -1e300, umin = 1e300, c = 0, rho = 0;
  };
  Bounds sub_block_bounds(std::int64_t l, int m, int mi) const {
    Bounds bd;
    for (int i = 1; i <= mi; ++i) {
      bd.lmax = std::max(bd.lmax, lo_[idx(l + i)]);
      bd.umin = std::min(bd.umin, hi_[idx(l + i)]);
    }
    const double y0 = refy(l), y1 = ry_[idx(l + m)];
    const double acc = (rv_[idx(l + m)] - refv(l)) / (m * h_);  // mean acceleration, um/s^2
    bd.c = acc * h_ * h_ / 2;
    for (int i = 1; i < m; ++i) {
      const double par = y0 + (y1 - y0) * i / m - bd.c * i * (m - i);
      bd.rho = std::max(bd.rho, std::fabs(ry_[idx(l + i)] - par));
    }
    bd.rho = bd.rho * (1 + 1e-9) + 1e-12 * (std::fabs(y0) + std::fabs(y1) + 1);  // rounding of the sums
    return bd;
  }

  // The first sample in 1..mi at which the bridge path of a particle leaves its cell, or 0.
  // The path is S(i) = Yl + g i - c i (m - i) (the parabola of the reference plus the chord of the
  // particle's own part) within +- bound (rho plus the bend of the particle's bridge); only the
  // samples where S +- bound can reach a boundary are evaluated exactly.
  int first_exit(std::int64_t l, const SubBlock& t, int mi, double Yl, double Yr, double bound, const Bounds& bd,
                 double uly, double ulv, double ury, double urv) const {
    const double m = t.m, c = bd.c, g = (Yr - Yl) / m;
    const double b1 = g - c * m;  // S(i) = c i^2 + b1 i + Yl
    double smin = std::min(Yl, Yr), smax = std::max(Yl, Yr);
    if (c != 0) {
      const double iv = -b1 / (2 * c);
      if (iv > 0 && iv < m) {
        const double sv = Yl + iv * (b1 + c * iv);
        smin = std::min(smin, sv);
        smax = std::max(smax, sv);
      }
    }
    if (smin - bound >= bd.lmax && smax + bound < bd.umin) return 0;
    int iv0[4], iv1[4], nv = 0;
    // the integer intervals of [1, mi] where a2 i^2 + a1 i + a0 >= 0, widened by one sample
    auto where = [&](double a2, double a1, double a0) {
      auto push = [&](double x0, double x1) {
        const double lim = mi + 2.0;
        x0 = std::max(-lim, std::min(lim, x0));
        x1 = std::max(-lim, std::min(lim, x1));
        const int a = std::max(1, static_cast<int>(std::floor(x0)) - 1), b = std::min(mi, static_cast<int>(std::ceil(x1)) + 1);
        if (a <= b) iv0[nv] = a, iv1[nv] = b, ++nv;
      };
      const double inf = 1e300;
      if (a2 == 0) {
        if (a1 > 0) push(-a0 / a1, inf);
        else if (a1 < 0) push(-inf, -a0 / a1);
        else if (a0 >= 0) push(-inf, inf);
        return;
      }
      const double disc = a1 * a1 - 4 * a2 * a0;
      if (disc < 0) {
        if (a2 > 0) push(-inf, inf);  // >= 0 everywhere
        return;
      }
      const double sq = std::sqrt(disc);
      double r0 = (-a1 - sq) / (2 * a2), r1 = (-a1 + sq) / (2 * a2);
      if (r0 > r1) std::swap(r0, r1);
      if (a2 > 0) {
        push(-inf, r0);
        push(r1, inf);
      } else {
        push(r0, r1);
      }
    };
    if (smax + bound >= bd.umin) where(c, b1, Yl + bound - bd.umin);   // S + bound >= umin
    if (smin - bound < bd.lmax) where(-c, -b1, bd.lmax + bound - Yl);  // S - bound < lmax
    // the intervals in increasing order; each sample evaluated once
    for (int a = 1; a < nv; ++a)
      for (int b = a; b > 0 && iv0[b] < iv0[b - 1]; --b) std::swap(iv0[b], iv0[b - 1]), std::swap(iv1[b], iv1[b - 1]);
    int next = 1;
    for (int k = 0; k < nv; ++k) {
      for (int i = std::max(iv0[k], next); i <= iv1[k]; ++i) {
        const std::size_t q = idx(l) + static_cast<std::size_t>(i), j = static_cast<std::size_t>(i);
        const double y = ry_[q] + h_ * (t.pya[j] * uly + t.pyb[j] * ulv + t.kya[j] * ury + t.kyb[j] * urv);
        if (y < lo_[q] || y >= hi_[q]) return i;
      }
      next = std::max(next, iv1[k] + 1);
    }
    return 0;
  }

  struct Pass {
    std::int64_t end = 0;
    Moments mo;  // weights and mean (no covariance) of the end cloud
  };

  // Bootstrap propagation from cloud `in` (at s) over (s, b] into `out`, in sub-blocks, the cell
  // checked at every sample; the estimates written at every sample passed but the one it stops at
  // (the caller's). The backbone stops early at a sub-block end where the ESS fell below
  // kStopFraction N (the piece ends there); a shadow (estimates only) resamples there instead.
  Pass forward(std::int64_t s, std::int64_t b, const Cloud& in, Cloud& out, bool shadow) {
    const bool change = change_at(b);
    bool first = true;
    for (std::int64_t l = s; l < b;) {
      const std::int64_t r = std::min(l + n_sub_, b);
      const int m = static_cast<int>(r - l);
      const SubBlock& t = table(m);
      const bool last = r == b && change;
      const int mi = last ? m - 1 : m;
      const Bounds bd = sub_block_bounds(l, m, mi);
      std::fill(buckets_.begin(), buckets_.begin() + 5 * (m + 1), 0.0);
      double aw = 0, aw2 = 0, al_y = 0, al_v = 0, ar_y = 0, ar_v = 0;  // alive through the sub-block
      const double sh = sig_ * h_, yl0 = refy(l), yr0 = ry_[idx(r)];
      const double lob = lo_[idx(b)], hib = hi_[idx(b)];
      const Cloud& src = first ? in : out;
      for (std::size_t i = 0; i < n_; ++i) {
        const double w = src.w[i];
        if (w <= 0) {
          out.w[i] = 0;
          continue;
        }
        ++out_.particle_steps;
        const double z1 = rng_.next(), z2 = m >= 2 ? rng_.next() : 0.0;
        const double ey = sh * t.l00 * z1, ev = sh * (t.l10 * z1 + t.l11 * z2);
        const double uly = src.uy[i], ulv = src.uv[i];
        const double ury = uly + m * ulv + ey, urv = ulv + ev;
        const double Yl = yl0 + h_ * uly, Yr = yr0 + h_ * ury;
        int exit = 0;
        if (last && !(Yr >= lob && Yr < hib)) exit = m;
        if (mi > 0) {
          const double bound = bd.rho + h_ * (t.beta1 * std::fabs(ey) + t.beta2 * std::fabs(ev));
          const int e = first_exit(l, t, mi, Yl, Yr, bound, bd, uly, ulv, ury, urv);
          if (e > 0) exit = e;
        }
        out.uy[i] = ury;
        out.uv[i] = urv;
        if (exit > 0) {
          double* bk = &buckets_[5 * static_cast<std::size_t>(exit)];
          bk[0] += w, bk[1] += w * uly, bk[2] += w * ulv, bk[3] += w * ury, bk[4] += w * urv;
          out.w[i] = 0;
        } else {
          aw += w, aw2 += w * w, al_y += w * uly, al_v += w * ulv, ar_y += w * ury, ar_v += w * urv;
          out.w[i] = w;
        }
      }
      first = false;
      const double ess = aw2 > 0 ? aw * aw / aw2 : 0.0, nd = static_cast<double>(n_);
      const bool stop = r == b || (!shadow && ess < kStopFraction * nd);
      double sw = aw, sly = al_y, slv = al_v, sry = ar_y, srv = ar_v;
      for (int i = 1; i <= m; ++i) {
        const double* bk = &buckets_[5 * static_cast<std::size_t>(i)];
        sw += bk[0], sly += bk[1], slv += bk[2], sry += bk[3], srv += bk[4];
      }
      for (int i = 1; i < m || (i == m && !stop); ++i) {
        const double* bk = &buckets_[5 * static_cast<std::size_t>(i)];
        sw -= bk[0], sly -= bk[1], slv -= bk[2], sry -= bk[3], srv -= bk[4];
        const auto j = static_cast<std::size_t>(i);
        const double uy = sw > 0 ? (t.pya[j] * sly + t.pyb[j] * slv + t.kya[j] * sry + t.kyb[j] * srv) / sw : 0.0;
        const double uv = sw > 0 ? (t.pva[j] * sly + t.pvb[j] * slv + t.kva[j] * sry + t.kvb[j] * srv) / sw : 0.0;
        write_output(l + i, uy, uv, sw);
      }
      if (stop) {
        Pass p;
        p.end = r;
        p.mo.sw = aw;
        p.mo.sw2 = aw2;
        p.mo.my = aw > 0 ? ar_y / aw : 0.0;
        p.mo.mv = aw > 0 ? ar_v / aw : 0.0;
        return p;
      }
      if (shadow && ess < c_.resample_fraction * nd && aw > 0) {
        resample(out, tmp_, nullptr);
        std::swap(out, tmp_);
      }
      l = r;
    }
    return {};  // (not reached: the last sub-block ends at b)
  }

  // The pin-aware proposal from cloud `in` (at s) over (s, b], b a count change, into `out`: the
  // state at b-1 drawn given the particle's start conditioned on the crossing pair (b-1 in the old
  // cell, b in the new one), the path s .. b-1 by conditional draws, the old cell checked at
  // s+1 .. b-1. Returns the end cloud's moments.
  Moments pin_aware(std::int64_t s, std::int64_t b, const Cloud& in, Cloud& out) {
    const std::int64_t mm = b - 1 - s;
    const double md = static_cast<double>(mm);
    const double q = sig_ * sig_ * h_ * h_;  // scale of A
    const double syy = q * t2(md, gam_), syv = q * t1(md, gam_), svv = q * md;
    const double h2s2 = h_ * h_ * sig_ * sig_;  // var of h nu (um/s)^2
    const double y1ref = refy(b - 1);
    const double dR = ry_[idx(b)] - y1ref;
    const double L1 = lo_[idx(b - 1)], U1 = hi_[idx(b - 1)], L2 = lo_[idx(b)], U2 = hi_[idx(b)];
    for (std::size_t i = 0; i < n_; ++i) {
      out.uy[i] = in.uy[i];
      out.uv[i] = in.uv[i];
      out.w[i] = in.w[i];
      if (in.w[i] <= 0) continue;
      ++out_.particle_steps;
      const double my = in.uy[i] + md * in.uv[i], mv = in.uv[i];
      double uy, uv, hnu, wt;
      if (mm == 0) {
        // Y1 fixed; S = dR + h uv + g h^2 nu: nu truncated so that Y1 + S is in the new cell.
        uy = my;
        uv = mv;
        const double Y1 = y1ref + h_ * uy;
        if (!(Y1 >= L1 && Y1 < U1)) {
          out.w[i] = 0;
          continue;
        }
        const double sd = h_ * gam_ * std::sqrt(h2s2);  // std of S (um)
        const double mS = dR + h_ * uv;
        const double za = (L2 - Y1 - mS) / sd, zb = (U2 - Y1 - mS) / sd;
        wt = normal_interval(za, zb);
        if (!(wt > 0)) {
          out.w[i] = 0;
          continue;
        }
        hnu = (sd * truncated_normal(za, zb, rng_)) / (h_ * gam_);
      } else {
        const double vS = h_ * h_ * (svv + gam_ * gam_ * h2s2);  // var of S (um^2)
        const double mS = dR + h_ * mv;
        const double S = mS + std::sqrt(vS) * rng_.next();
        const double cy = h_ * syv;  // cov(uy, S)
        const double muy = my + cy / vS * (S - mS);
        const double vy = std::max(0.0, syy - cy * cy / vS);
        const double ylo = (std::max(L1, L2 - S) - y1ref) / h_, yhi = (std::min(U1, U2 - S) - y1ref) / h_;
        if (!(yhi > ylo)) {
          out.w[i] = 0;
          continue;
        }
        if (vy > 0) {
          const double sd = std::sqrt(vy);
          const double za = (ylo - muy) / sd, zb = (yhi - muy) / sd;
          wt = normal_interval(za, zb);
          if (!(wt > 0)) {
            out.w[i] = 0;
            continue;
          }
          uy = muy + sd * truncated_normal(za, zb, rng_);
        } else {
          if (!(muy >= ylo && muy < yhi)) {
            out.w[i] = 0;
            continue;
          }
          wt = 1;
          uy = muy;
        }
        // (uv, h nu) given uy and h uv + g h^2 nu = S - dR.
        const double a = mv + (syy > 0 ? syv / syy * (uy - my) : 0.0);
        const double tau2 = std::max(0.0, svv - (syy > 0 ? syv * syv / syy : 0.0));
        const double sp = (S - dR) / h_;  // = uv + g h nu
        const double g2 = gam_ * gam_ * h2s2, den = tau2 + g2;
        const double mx = a + tau2 * (sp - a) / den, vx = tau2 * g2 / den;
        uv = mx + (vx > 0 ? std::sqrt(vx) * rng_.next() : 0.0);
        hnu = (sp - uv) / gam_;
      }
      ey_[i] = uy;
      ev_[i] = uv;
      nu_[i] = hnu;
      out.w[i] *= wt;
    }
    // The path s .. b-1, conditioned on its end, in sub-blocks; the old cell checked inside.
    const std::int64_t E = b - 1;
    for (std::int64_t l = s; l < E;) {
      const std::int64_t r = std::min(l + n_sub_, E);
      const int m = static_cast<int>(r - l);
      const SubBlock& t = table(m);
      const Bounds bd = sub_block_bounds(l, m, m);
      // u_r | u_l, u_E: mean Phi^m u_l + C (u_E - Phi^(E-l) u_l), cov q (A_m - C Phi^(E-r) A_m).
      const double rem = static_cast<double>(E - r), tot = static_cast<double>(E - l);
      M2 C{}, L{};
      if (r < E) {
        C = mul(mul(a_mat(m, gam_), phi_t(rem)), a_inv(tot, gam_));
        const M2 cov = sub(a_mat(m, gam_), mul(mul(C, phi(rem)), a_mat(m, gam_)));
        chol2(q * cov.a, q * 0.5 * (cov.b + cov.c), q * cov.d, L.a, L.c, L.d);
      }
      const double yl0 = refy(l), yr0 = ry_[idx(r)];
      for (std::size_t i = 0; i < n_; ++i) {
        if (out.w[i] <= 0) continue;
        ++out_.particle_steps;
        const double uly = out.uy[i], ulv = out.uv[i];
        double ury, urv;
        if (r < E) {
          const double dy = ey_[i] - (uly + tot * ulv), dv = ev_[i] - ulv;
          const double z1 = rng_.next(), z2 = rng_.next();
          ury = uly + m * ulv + C.a * dy + C.b * dv + L.a * z1;
          urv = ulv + C.c * dy + C.d * dv + L.c * z1 + L.d * z2;
        } else {
          ury = ey_[i];
          urv = ev_[i];
        }
        const double ery = ury - (uly + m * ulv), erv = urv - ulv;  // the sub-block's own noise
        const double Yl = yl0 + h_ * uly, Yr = yr0 + h_ * ury;
        const double bound = bd.rho + h_ * (t.beta1 * std::fabs(ery) + t.beta2 * std::fabs(erv));
        if (first_exit(l, t, m, Yl, Yr, bound, bd, uly, ulv, ury, urv) > 0) {
          out.w[i] = 0;
          continue;
        }
        out.uy[i] = ury;
        out.uv[i] = urv;
      }
      l = r;
    }
    // To b: u_b = Phi u_E + h nu (g, 1).
    double wmax = 0;
    for (std::size_t i = 0; i < n_; ++i) {
      if (out.w[i] <= 0) continue;
      const double uy = ey_[i], uv = ev_[i];
      out.uy[i] = uy + uv + gam_ * nu_[i];
      out.uv[i] = uv + nu_[i];
      wmax = std::max(wmax, out.w[i]);
    }
    if (wmax > 0)
      for (double& w : out.w) w /= wmax;
    return moments(out);
  }

  // Whether the crossing at b pins the position much tighter than the start cloud (moments m0)
  // predicts: the predicted spread of y at b against the width of the pin (|v| h, at most Delta).
  bool sharp(std::int64_t s, std::int64_t b, const Moments& m0) const {
    if (!(m0.sw > 0)) return true;
    const double n = static_cast<double>(b - s);
    const double var = h_ * h_ * (m0.cyy + 2 * n * m0.cyv + n * n * m0.cvv) + sig_ * sig_ * std::pow(h_, 4) * t2(n, gam_);
    const double pin = std::min(std::fabs(ry_[idx(b)] - refy(b - 1) + h_ * m0.mv), m_.delta_um);
    return std::sqrt(var) > c_.pin_ratio * pin;
  }

  // One piece from s towards b; returns where it ended (b, or earlier where the ESS fell).
  std::int64_t piece(std::int64_t s, std::int64_t b) {
    ++out_.pieces;
    ps_ = s;
    // The reference from the (re-centred) start, with the measured input.
    double ry = rys_, rv = rvs_;
    for (std::int64_t k = s + 1; k <= b; ++k) {
      const double ak = a_[idx(k - 1)];
      ry += h_ * rv + gy_ * ak;
      rv += h_ * ak;
      ry_[idx(k)] = ry;
      rv_[idx(k)] = rv;
    }
    bool pin = false;
    if (change_at(b)) {
      if (c_.proposal == BayesConfig::Proposal::pin_aware) pin = true;
      else if (c_.proposal == BayesConfig::Proposal::adaptive) pin = sharp(s, b, mo_);
    }
    Moments mo;
    if (pin) {
      forward(s, b, cl_, sh_, true);  // the estimates inside the piece: the pin is their future
      mo = pin_aware(s, b, cl_, nx_);
      ++out_.pin_aware_pieces;
    } else {
      const Pass p = forward(s, b, cl_, nx_, false);
      b = p.end;
      mo = p.mo;
    }
    if (mo.ess() < n_min_ && change_at(b) && !pin) {  // a bootstrap that collapsed: the pin-aware draw
      mo = pin_aware(s, b, cl_, nx_);
      ++out_.rescues;
    }
    if (!lags_.empty()) remember(s, b);  // the end cloud before any resampling
    if (mo.ess() < n_min_) {
      regenerate(s, b);
      out_.regenerations.push_back(b);
      mo = moments(nx_);
    }
    write_output(b, mo.my, mo.mv, mo.sw);
    out_.min_ess_fraction = std::min(out_.min_ess_fraction, mo.ess() / static_cast<double>(n_));
    std::vector<std::int32_t> parent;
    double my = mo.my, mv = mo.mv;
    if (mo.ess() < c_.resample_fraction * static_cast<double>(n_)) {
      resample(nx_, cl_, &parent, &my, &mv);
      ++out_.resamplings;
    } else {
      std::swap(cl_, nx_);
    }
    if (!lags_.empty()) hist_.back().parent = std::move(parent);
    // Re-centre: the next piece's reference starts at the cloud's mean.
    rys_ = ry_[idx(b)] + h_ * my;
    rvs_ = rv_[idx(b)] + mv;
    recentre(my, mv);
    ps_ = b;
    if (!lags_.empty() && static_cast<double>(b - last_sweep_) * h_ >= sweep_every()) {
      sweep(false);
      last_sweep_ = b;
    }
    return b;
  }

  // Subtracts (my, mv) from cl_ and takes its moments for the next piece.
  void recentre(double my, double mv) {
    Moments mo;
    for (std::size_t i = 0; i < n_; ++i) {
      const double w = cl_.w[i];
      const double dy = cl_.uy[i] -= my, dv = cl_.uv[i] -= mv;
      if (w <= 0) continue;
      mo.sw += w;
      mo.sw2 += w * w;
      mo.my += w * dy;
      mo.mv += w * dv;
      mo.cyy += w * dy * dy;
      mo.cyv += w * dy * dv;
      mo.cvv += w * dv * dv;
    }
    if (mo.sw > 0) {
      mo.my /= mo.sw;
      mo.mv /= mo.sw;
      mo.cyy = mo.cyy / mo.sw - mo.my * mo.my;
      mo.cyv = mo.cyv / mo.sw - mo.my * mo.mv;
      mo.cvv = mo.cvv / mo.sw - mo.mv * mo.mv;
    }
    mo_ = mo;
  }

  double sweep_every() const {
    double lmin = lags_.front();
    for (double l : lags_) lmin = std::min(lmin, l);
    return std::max(lmin / 2, h_);
  }

  // Systematic resampling of src into dst (weights 1); the parents (dst index -> src index) into
  // *parent and the mean of dst into *my, *mv if given.
  void resample(const Cloud& src, Cloud& dst, std::vector<std::int32_t>* parent, double* my = nullptr,
                double* mv = nullptr) {
    double total = 0;
    for (double w : src.w) total += std::max(0.0, w);
    if (!(total > 0)) {
      dst = src;
      return;
    }
    if (parent) parent->assign(n_, 0);
    const double step = total / static_cast<double>(n_);
    double pointer = rng_.engine().uniform() * step, cdf = std::max(0.0, src.w[0]), sy = 0, sv = 0;
    std::size_t j = 0;
    for (std::size_t i = 0; i < n_; ++i) {
      while (pointer > cdf && j + 1 < n_) cdf += std::max(0.0, src.w[++j]);
      if (parent) (*parent)[i] = static_cast<std::int32_t>(j);
      dst.uy[i] = src.uy[j];
      dst.uv[i] = src.uv[j];
      dst.w[i] = 1;
      sy += dst.uy[i];
      sv += dst.uv[i];
      pointer += step;
    }
    if (my) *my = sy / static_cast<double>(n_);
    if (mv) *mv = sv / static_cast<double>(n_);
  }

  // A collapsed cloud (ESS < n_min) rebuilt at b into nx_ from a Gaussian: the moments of the
  // piece's start cloud propagated to b with the process noise (the predictive), conditioned
  // exactly on the cells of b (and of b-1 after a crossing): v~ drawn from the predictive, y~
  // given v~ from its conditional truncated to where the cells allow it, the weight that
  // interval's probability. What the particles knew beyond the predictive's two moments is
  // forgotten; the next crossings restore it (in practice this happens while the first crossings
  // collapse the prior, and rarely after).
  void regenerate(std::int64_t s, std::int64_t b) {
    const double n = static_cast<double>(b - s), q = sig_ * sig_ * h_ * h_;
    const Moments& ms = mo_;  // the start cloud's
    double my = ms.my + n * ms.mv, mv = ms.mv;
    const M2 cs{ms.cyy, ms.cyv, ms.cyv, ms.cvv};
    const M2 pc = mul(mul(phi(n), cs), phi_t(n));
    double pyy = pc.a + q * t2(n, gam_), pyv = pc.b + q * t1(n, gam_), pvv = pc.d + q * n;
    if (!(ms.sw > 0)) {  // (no start weights: the prior's scale)
      my = mv = 0;
      pyy = std::pow(m_.delta_um / h_, 2);
      pyv = 0;
      pvv = std::pow(c_.prior_v_mps * kUmPerM, 2);
    }
    const bool change = change_at(b);
    const double L2 = lo_[idx(b)], U2 = hi_[idx(b)];
    const double L1 = change ? lo_[idx(b - 1)] : -1e300, U1 = change ? hi_[idx(b - 1)] : 1e300;
    const double ryb = ry_[idx(b)], rvb = rv_[idx(b)];
    const double sv = std::sqrt(std::max(pvv, 0.0));
    const double byv = pvv > 0 ? pyv / pvv : 0.0, sy = std::sqrt(std::max(0.0, pyy - byv * pyv));
    double wmax = 0;
    for (std::size_t i = 0; i < n_; ++i) {
      const double uv = mv + sv * rng_.next();
      // Y2 = ryb + h uy in [L2, U2) and Y1 = Y2 - h (rvb + uv) - h^2 (w - 1/2) a_b-1 in [L1, U1)
      const double back = h_ * (rvb + uv) + (gy_ - h_ * h_) * a_[idx(b - 1)];
      const double lo = std::max(L2, L1 + back), hi = std::min(U2, U1 + back);
      const double ulo = (lo - ryb) / h_, uhi = (hi - ryb) / h_, mu = my + byv * (uv - mv);
      double uy = mu, w = 0;
      if (hi > lo) {
        if (sy > 0) {
          const double za = (ulo - mu) / sy, zb = (uhi - mu) / sy;
          w = normal_interval(za, zb);
          if (w > 0) uy = mu + sy * truncated_normal(za, zb, rng_);
        } else if (mu >= ulo && mu < uhi) {
          w = 1;
        }
      }
      nx_.uy[i] = uy;
      nx_.uv[i] = uv;
      nx_.w[i] = w;
      wmax = std::max(wmax, w);
    }
    if (wmax > 0)
      for (double& w : nx_.w) w /= wmax;
    // The smoother's record of this piece: the new cloud stands for its end cloud.
    if (!hist_.empty() && hist_.back().b == b) {
      Stored& st = hist_.back();
      double sw = 0;
      for (double w : nx_.w) sw += w;
      for (std::size_t i = 0; i < n_; ++i) {
        st.ey[i] = static_cast<float>(nx_.uy[i]);
        st.ev[i] = static_cast<float>(nx_.uv[i]);
        st.w[i] = static_cast<float>(sw > 0 ? nx_.w[i] / sw : 0.0);
      }
    }
  }

  // The smoother's record of the piece (s, b]: its start cloud cl_ and its end cloud nx_.
  void remember(std::int64_t s, std::int64_t b) {
    Stored st;
    st.s = s;
    st.b = b;
    st.sy.resize(n_);
    st.sv.resize(n_);
    st.ey.resize(n_);
    st.ev.resize(n_);
    st.w.resize(n_);
    double wsum = 0;
    for (double w : nx_.w) wsum += std::max(0.0, w);
    for (std::size_t i = 0; i < n_; ++i) {
      st.sy[i] = static_cast<float>(cl_.uy[i]);
      st.sv[i] = static_cast<float>(cl_.uv[i]);
      st.ey[i] = static_cast<float>(nx_.uy[i]);
      st.ev[i] = static_cast<float>(nx_.uv[i]);
      st.w[i] = static_cast<float>(wsum > 0 ? std::max(0.0, nx_.w[i]) / wsum : 0.0);
    }
    st.done.assign(lags_.size(), false);
    hist_.push_back(std::move(st));
  }

  bool pending(const Stored& st) const {
    for (bool d : st.done)
      if (!d) return true;
    return false;
  }

  // Maps the newest weights back through the stored pieces and writes the smoothed estimates of
  // every piece whose end lies at least its lag before the newest piece's end (all when final).
  void sweep(bool final) {
    std::size_t oldest = hist_.size();
    for (std::size_t p = 0; p < hist_.size() && oldest == hist_.size(); ++p)
      if (pending(hist_[p])) oldest = p;
    if (oldest < hist_.size()) {
      const std::int64_t e = hist_.back().b;
      std::vector<double> W(hist_.back().w.begin(), hist_.back().w.end()), W2(n_);
      for (std::size_t p = hist_.size(); p-- > oldest;) {
        Stored& st = hist_[p];
        for (std::size_t q = 0; q < lags_.size(); ++q)
          if (!st.done[q] && (final || static_cast<double>(e - st.b) * h_ >= lags_[q])) {
            smooth_piece(st, W, q);
            st.done[q] = true;
          }
        if (p == oldest) break;
        // Start particle i of piece p is end particle parent[i] of piece p - 1 (i itself when
        // that piece ended without a resampling).
        const Stored& prev = hist_[p - 1];
        if (!prev.parent.empty()) {
          std::fill(W2.begin(), W2.end(), 0.0);
          for (std::size_t i = 0; i < n_; ++i) W2[static_cast<std::size_t>(prev.parent[i])] += W[i];
          W.swap(W2);
        }
      }
    }
    // Drop the pieces no later sweep needs: those before the oldest one still pending.
    std::size_t keep = 0;
    while (keep < hist_.size() && !pending(hist_[keep])) ++keep;
    if (keep == hist_.size() && keep > 0) --keep;  // the newest stays: its weights start a sweep
    hist_.erase(hist_.begin(), hist_.begin() + static_cast<std::ptrdiff_t>(keep));
  }

  // The smoothed estimates of the piece's samples: the mean of its particles' bridges (start to
  // end) weighted by W.
  void smooth_piece(const Stored& st, const std::vector<double>& W, std::size_t q) {
    double sw = 0, ssy = 0, ssv = 0, sey = 0, sev = 0;
    for (std::size_t i = 0; i < n_; ++i) {
      const double w = W[i];
      if (w <= 0) continue;
      sw += w;
      ssy += w * st.sy[i];
      ssv += w * st.sv[i];
      sey += w * st.ey[i];
      sev += w * st.ev[i];
    }
    if (!(sw > 0)) return;
    ssy /= sw, ssv /= sw, sey /= sw, sev /= sw;
    const double n = static_cast<double>(st.b - st.s);
    for (std::int64_t k = st.s + 1; k <= st.b; ++k) {
      M2 p, kk;
      bridge(static_cast<double>(k - st.s), n, gam_, p, kk);
      const double uy = p.a * ssy + p.b * ssv + kk.a * sey + kk.b * sev;
      const double uv = p.c * ssy + p.d * ssv + kk.c * sey + kk.d * sev;
      const std::size_t j = idx(k);
      out_.smooth_y_um[q][j] = static_cast<double>(c0_) * m_.delta_um + ry_[j] + h_ * uy + o_[j];
      out_.smooth_v_mps[q][j] = (rv_[j] + uv + vo(k)) / kUmPerM;
    }
  }

  void final_moments() {
    const std::size_t j = idx(k_ - 1);
    out_.final_mean[0] = out_.y_um[j];
    out_.final_mean[1] = out_.v_mps[j];
    // The last cloud's spread (y = R_y + h uy + o, v = R_v + uv + w_v h a), plus the newest
    // sample's own noise n_K: y = y~ + w_y h^2 n, v = v~ + w_v h n.
    const double ny = m_.newest_y_weight * h_ * h_ * sig_, nv = m_.newest_v_weight * h_ * sig_;
    out_.final_cov[0] = h_ * h_ * mo_.cyy + ny * ny;
    out_.final_cov[1] = (h_ * mo_.cyv + ny * nv) / kUmPerM;
    out_.final_cov[2] = (mo_.cvv + nv * nv) / (kUmPerM * kUmPerM);
  }

  BayesModel m_;
  BayesConfig c_;
  const std::vector<Count>& counts_;
  common::NormalGenerator rng_;
  std::int64_t k_ = 0, n_sub_ = 1, n_ck_ = 1;
  std::size_t n_ = 0;
  double h_ = 0, sig_ = 0, n_min_ = 8;
  double gam_ = 1, gy_ = 0;  // the model's input column in y~, v~: h (gam h, 1)
  Count c0_ = 0;
  std::vector<double> a_, o_, lo_, hi_, ry_, rv_;  // per sample: input, offsets, cells, reference
  std::vector<double> lags_;
  std::vector<double> buckets_;
  std::vector<SubBlock> tables_;
  Cloud cl_, nx_, sh_, tmp_;     // current (start), next (end), shadow, scratch
  std::vector<double> ey_, ev_, nu_;  // pin-aware: the drawn state at b-1 and the last noise
  Moments mo_;                   // of cl_
  std::int64_t ps_ = 0, last_sweep_ = 0;
  double rys_ = 0, rvs_ = 0;     // the current piece's reference at its start
  std::vector<Stored> hist_;
  BayesRun out_;
};

}  // namespace

BayesModel bayes_model(double step_s, double delta_um, double accel_sigma_mps2, double control_period_s) {
  BayesModel m;
  m.step_s = step_s;
  m.delta_um = delta_um;
  m.accel_sigma_mps2 = accel_sigma_mps2;
  if (!(std::isfinite(control_period_s) && control_period_s >= 0))
    throw std::invalid_argument("bayes: control_period_s must be finite and >= 0");
  if (control_period_s == 0) {  // an acceleration that varies continuously: linear between the samples
    m.newest_v_weight = 0.5;
    m.newest_y_weight = 1.0 / 6;
    return m;
  }
  // In units of the control period: the interval (t0, t0 + H]; segment boundaries at the integers.
  // A sample at t reads the segment holding t^- (the plant step before it): [ceil(t) - 1, ceil(t)).
  const double H = step_s / control_period_s;
  if (!(H > 1 + 1e-9)) {  // the whole interval within one segment, the one the newest sample reads
    m.newest_v_weight = 1;
    m.newest_y_weight = 0.5;
    return m;
  }
  // Averaged over the alignments of the sample grid against the segment grid (one full period
  // when H is rational with a small denominator, else 64 sample intervals).
  int intervals = 64;
  for (int q = 1; q <= 64; ++q)
    if (std::fabs(H * q - std::round(H * q)) < 1e-9) {
      intervals = q;
      break;
    }
  double wv = 0, wy = 0;
  for (int k = 0; k < intervals; ++k) {
    const double t0 = k * H, t1 = t0 + H;
    const double cp = std::ceil(t0 - 1e-9) - 0.5, cc = std::ceil(t1 - 1e-9) - 0.5;  // centres of the read segments
    double v1 = 0, y1 = 0;
    for (double a = t0; a < t1 - 1e-12;) {
      const double b = std::min(t1, std::floor(a + 1e-9) + 1);
      const double mid = 0.5 * (a + b), centre = std::floor(a + 1e-9) + 0.5;
      const double f = centre >= cc - 1e-9 ? 1.0 : (centre <= cp + 1e-9 ? 0.0 : (centre - cp) / (cc - cp));
      v1 += f * (b - a);
      y1 += f * (b - a) * (t1 - mid);  // int_a^b (t1 - tau) d tau
      a = b;
    }
    wv += v1 / H;
    wy += y1 / (H * H);
  }
  m.newest_v_weight = wv / intervals;
  m.newest_y_weight = wy / intervals;
  return m;
}

BayesRun run_bayes(const BayesModel& m, const BayesConfig& c, const std::vector<Count>& counts,
                   const std::vector<double>& a_m_mps2) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("bayes: " + what); };
  if (!(std::isfinite(m.step_s) && m.step_s > 0)) bad("step_s must be finite and > 0");
  if (!(std::isfinite(m.delta_um) && m.delta_um > 0)) bad("delta_um must be finite and > 0");
  if (!(std::isfinite(m.accel_sigma_mps2) && m.accel_sigma_mps2 > 0)) bad("accel_sigma_mps2 must be finite and > 0");
  if (!(m.newest_v_weight >= 0.5 && m.newest_v_weight <= 1)) bad("newest_v_weight must be in [0.5, 1]");
  if (!(m.newest_y_weight >= 0 && m.newest_y_weight <= 0.5)) bad("newest_y_weight must be in [0, 0.5]");
  if (c.particles < 1 || c.particles > (std::int64_t{1} << 30)) bad("particles must be in [1, 2^30]");
  if (!(std::isfinite(c.prior_v_mps) && c.prior_v_mps >= 0)) bad("prior_v_mps must be finite and >= 0");
  if (!(std::isfinite(c.sub_block_s) && c.sub_block_s > 0)) bad("sub_block_s must be finite and > 0");
  if (!(std::isfinite(c.checkpoint_s) && c.checkpoint_s > 0)) bad("checkpoint_s must be finite and > 0");
  if (!(c.resample_fraction >= 0 && c.resample_fraction <= 1)) bad("resample_fraction must be in [0, 1]");
  if (!(std::isfinite(c.pin_ratio) && c.pin_ratio > 0)) bad("pin_ratio must be finite and > 0");
  for (double l : c.lags_s)
    if (!(std::isfinite(l) && l > 0)) bad("every lag must be finite and > 0");
  if (counts.size() != a_m_mps2.size()) bad("counts and a_m must have the same length");
  for (double a : a_m_mps2)
    if (!std::isfinite(a)) bad("a_m must be finite");
  return Filter(m, c, counts, a_m_mps2).run();
}

}  // namespace rkse::estimators
