// The converged Bayesian reference ("bayes") and its fixed-lag smoother ("bayes_smoother") of
// issue 17: an offline particle filter over a whole log with the exact cell likelihood.
// docs/estimators.md, "The Bayesian reference", derives it; this is the summary.
//
// Model: x = [y; v], the accelerometer a_m(k) reads a(t_k^-) - n_k, n_k iid N(0, sigma^2) (a
// fresh noise draw in every sample). Between two samples the acceleration is a staircase on the
// controller's update grid (the force is held between updates): the segment before t_k is the one
// a_m(k) reads, the segments in between lie on the line between the two read ones. Over
// [t_k-1, t_k] that makes, with alpha_k = a_m(k) + n_k,
//   v_k = v_k-1 + h ((1 - w_v) alpha_k-1 + w_v alpha_k),
//   y_k = y_k-1 + h v_k-1 + h^2 ((1/2 - w_y) alpha_k-1 + w_y alpha_k),
// w_v, w_y from the geometry (bayes_model()): held at the newest sample (w_v = 1, w_y = 1/2) when
// the controller updates no faster than the samples (the paper's 1 us reading, 20 kHz with a
// 50 us PID: exact), linear between the samples (1/2, 1/6) for a continuous acceleration, 0.6
// and 0.22 at 4 kHz with a 50 us PID. In y~_k = y_k - w_y h^2 alpha_k, v~_k = v_k - w_v h alpha_k
// the model is Markov in 2 states driven by alpha_k-1 alone:
//   v~_k = v~_k-1 + h alpha_k-1,  y~_k = y~_k-1 + h v~_k-1 + (1/2 + w_v) h^2 alpha_k-1.
// Measurement: count c_k says y_k is in [(c - 1/2) Delta, (c + 1/2) Delta) (eq. (3), the exact
// 0/1 likelihood), with y_k = y~_k + w_y h^2 (a_m(k) + n_k); the filter drops n_k there (a shift
// of w_y h^2 sigma: 2e-3 um at 4 kHz, 1e-6 um at 1 MHz).
// Prior: y_0 uniform over the cell of c_0, v_0 uniform in [-V, V] (default 0.5 m/s).
//
// Algorithm: a particle filter whose cost scales with the count changes, not with the samples.
//   - Pieces: the log is cut at every count change (a "crossing") and between two crossings into
//     equal pieces of at most checkpoint_s; the cloud is weighted, resampled (effective sample
//     size below resample_fraction N, systematic) and re-centred at each piece end.
//   - Inside a piece the particles move in sub-blocks of at most sub_block_s samples: one exact
//     draw of the sub-block's aggregated noise (closed-form covariance of the discrete model) and,
//     between its ends, the conditional mean of the path (the discrete bridge); every sample
//     inside is checked against its cell on that path (a bound on the bridge's bend finds the few
//     particles near a boundary; they are checked sample by sample). The filter's estimate at each
//     sample is the mean over the particles alive there, from running sums (O(1) per sample).
//   - A crossing pins the position to within |v| h of the boundary; after a long dwell the cloud
//     is microns wide and a bootstrap step would keep a few particles. Where the predicted spread
//     exceeds pin_ratio times the pin's width, the piece is redrawn with the pin-aware proposal:
//     the state before the crossing sampled from its Gaussian given the particle's start
//     conditioned on the two cells of the crossing pair (a truncated normal, the weight its
//     probability), the path back to the piece start by conditional (bridge) draws, the cell checked
//     inside. The estimates inside that piece come from a bootstrap pass (the pin is their future).
//   - If the cloud still collapses (ESS < a few particles: in practice only while the first
//     crossings collapse the prior), it is regenerated around the survivors; regenerations are
//     counted and reported per sample range.
//   - Smoother: the particles' genealogy. The estimate at a sample of a piece is the mean of the
//     bridges of that piece's particles weighted by the weights, at least lag_s later, of their
//     descendants (weights mapped back through the resamplings).
// Deterministic for a seed (rkse/sim/random.hpp's generator and normal transform).
#pragma once
#include <cstdint>
#include <vector>

#include "rkse/quantizer.hpp"

namespace rkse::estimators {

struct BayesModel {
  double step_s = 1e-6;              // h: sample k at t = k h
  double delta_um = 10;              // encoder resolution
  double accel_sigma_mps2 = 2.7;     // std of the accelerometer noise, one fresh draw per sample
  double newest_v_weight = 1;        // w_v: share of the newest sample in the velocity increment
  double newest_y_weight = 0.5;      // w_y: its share (times h^2) in the position increment
};

/// The model for samples every step_s of a stage whose force is updated every control_period_s
/// on the grid t = 0, T_c, 2 T_c, ... (the samples on t = 0, h, 2h, ...); 0: an acceleration
/// that varies continuously (linear between the samples). Where the alignment of the two grids
/// changes from one interval to the next, the weights are its average.
BayesModel bayes_model(double step_s, double delta_um, double accel_sigma_mps2, double control_period_s);

struct BayesConfig {
  std::int64_t particles = 4096;
  std::uint64_t seed = 1;
  double prior_v_mps = 0.5;          // v(0) uniform in [-V, V]
  double sub_block_s = 250e-6;       // one noise draw per sub-block (h: one per sample)
  double checkpoint_s = 4e-3;        // longest piece between weightings
  double resample_fraction = 0.5;    // resample when ESS < this * N
  double pin_ratio = 5;              // pin-aware proposal when predicted spread > this * pin width
  enum class Proposal { adaptive, bootstrap, pin_aware } proposal = Proposal::adaptive;  // tests
  std::vector<double> lags_s;        // fixed-lag smoothers (none: filter only)
  /// Tests: a Gaussian prior N([y0, v0], diag(std^2)) instead of the uniform one (y in um).
  bool gaussian_prior = false;
  double prior_y_um = 0, prior_y_std_um = 1, prior_v_mean_mps = 0, prior_v_std_mps = 0.01;
};

struct BayesRun {
  std::vector<double> y_um, v_mps;                    // filter: E[x_k | data up to k]
  std::vector<std::vector<double>> smooth_y_um, smooth_v_mps;  // per lag: E[x_k | data up to >= k + lag]
  std::int64_t pieces = 0, resamplings = 0, pin_aware_pieces = 0, rescues = 0;
  std::vector<std::int64_t> regenerations;            // sample index of every regeneration
  std::int64_t empty_samples = 0;                     // samples where no particle was alive
  std::int64_t particle_steps = 0;                    // particle moves (sub-blocks, pin draws): the cost
  double min_ess_fraction = 1;                        // smallest ESS / N at a piece end
  double final_mean[2] = {0, 0};                      // y (um), v (m/s) of the last sample
  double final_cov[3] = {0, 0, 0};                    // yy (um^2), yv (um m/s), vv ((m/s)^2)
};

/// Runs the filter (and the smoothers of c.lags_s) over samples k = 0 .. K-1 of a log at the
/// model's period: counts and accelerometer readings a_m (m/s^2). std::invalid_argument for a bad
/// model or configuration or logs of different lengths.
BayesRun run_bayes(const BayesModel& m, const BayesConfig& c, const std::vector<Count>& counts,
                   const std::vector<double>& a_m_mps2);

}  // namespace rkse::estimators
