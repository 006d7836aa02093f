// A log's twin: what `rkse tune` tunes on (docs/estimators.md "Tuning"). From a log without a truth
// column it builds (1) a trajectory, the log's motion as a fixed-interval smoother of encoder and
// accelerometer sees it, and (2) a model of the accelerometer's error as the log shows it: its
// white part (the sample-to-sample second differences), a lag and a scale error and a bias fitted to
// the motion (a filtered sensor's group delay makes a_m lag the motion; the lag's double integral
// returns to zero when the stage stops, which random noise of the same spectrum would not), and the
// spectrum of the rest where the encoder sees it (the real residual's spectrum less that of the
// quantisation, the latter computed on the twin itself). A surrogate log is the trajectory seen
// through an encoder of the log's resolution at a random grid offset and through the modelled
// accelerometer, with the truth known: the settings that are best on the surrogates are the ones
// chosen. Nothing assumes the accelerometer white.
#pragma once
#include <cstdint>
#include <vector>

#include "rkse/io/sample_csv.hpp"

namespace rkse::tools {

struct LoadedLog;

/// The accelerometer's error as the log shows it: a_m = (1 + s) LPF_lag(a) + b + n, n of one-sided
/// PSD `psd` (on `freq_hz`; the white floor above band_hz, where the encoder cannot see it).
struct AccelErrorModel {
  double white_std_mps2 = 0;   // std of one sample's white noise (robust second differences)
  double adc_step_mps2 = 0;    // the smallest step between the log's a_m values (0: continuous)
  double lag_s = 0;            // first-order lag (a filter's group delay); 0: none seen
  double scale_error = 0;      // s
  double bias_mps2 = 0;        // b, constant over the log
  double band_hz = 0;          // the band [0, band_hz) where the encoder sees the error
  std::vector<double> freq_hz, psd;  // one-sided PSD of n, (m/s^2)^2/Hz
  /// Standard deviation of n (sqrt of the integral of psd), for reports.
  double noise_std_mps2() const;
};

/// The twin of a log: its smoothed trajectory (the surrogates' truth) and its accelerometer model.
struct LogTwin {
  std::vector<double> t_s, y_um, v_mps, a_mps2;  // a_mps2[k]: held over [t_k, t_k+1) (the last: 0)
  AccelErrorModel accel;
  double resolution_um = 10, step_s = 0, ky = 1e6;
  std::uint64_t transitions = 0;  // count changes in the log
};

/// Identifies the twin of `log` (at least 64 rows, the period nominal within 1 %: the replay's
/// checks). Deterministic.
LogTwin identify_twin(const LoadedLog& log);

/// Surrogate `index` of the twin for `seed`: rows t_s, y_q_um, count, a_m_mps2 and the truth
/// y_true_um, v_true_mps; the encoder's grid offset uniform over a cell (the log's offset is not
/// known), the accelerometer's noise drawn with the project's portable generator. With
/// edge_resolution_s >= 0 the rows carry edge times: the latest boundary crossing of the
/// trajectory (linear between the samples), on a capture clock of that period (0: exact).
std::vector<io::Sample> surrogate_log(const LogTwin& twin, std::uint64_t seed, std::uint64_t index,
                                      double edge_resolution_s = -1);

}  // namespace rkse::tools
