// Output of runs: trace CSV (streamed through rkse::io::AtomicFile to a temporary file, renamed into place on commit so that
// no half-written file looks complete) and summary metrics (RMS and max|e| over a time window)
// as JSON (the metric itself, common::ErrorAccumulator, is rkse/common/metrics.hpp).
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rkse/io/atomic_file.hpp"
#include "rkse/common/metrics.hpp"
#include "rkse/sim/simulator.hpp"

namespace rkse::sim {

/// {"count", "rms", "max_abs", "t_max_s", "unit", "window": {"begin_s", "end_s"}} (end_s null if open).
nlohmann::json to_json(const common::ErrorStats& s, const common::TimeWindow& w, const std::string& unit);

/// Writes `j` (pretty, 2 spaces) to path atomically.
void write_json_file(const std::string& path, const nlohmann::json& j);

/// One column of a trace: its name and how to read it from a Sample. `count` is the one integer
/// column (exact as an int64); every other column is real. The table is what TraceWriter writes
/// and what the Python module's rkse.simulate returns.
struct TraceColumn {
  const char* name;
  double (*real)(const Sample&);  // nullptr for the integer column
  Count (*integer)(const Sample&);  // nullptr for the real columns
};
/// t_s, y_um, v_mps, a_mps2, count, y_q_um, a_m_mps2, u_v, d_n, y_ref_um.
const std::vector<TraceColumn>& trace_columns();

/// Trace CSV: header of trace_columns() then the extra (e.g. estimator) columns; numbers in
/// shortest round-trip form.
class TraceWriter {
 public:
  static const std::vector<std::string>& base_columns();
  /// extra column names: non-empty, [A-Za-z0-9_.] only, distinct from each other and the base.
  TraceWriter(const std::string& path, std::vector<std::string> extra_columns);
  /// One row; extras.size() must equal the number of extra columns (std::invalid_argument).
  void row(const Sample& s, const double* extras, std::size_t n_extras);
  void row(const Sample& s, std::initializer_list<double> extras) { row(s, extras.begin(), extras.size()); }
  void commit() { file_.commit(); }
  std::size_t rows() const noexcept { return rows_; }

 private:
  io::AtomicFile file_;  // written to path + ".partial", renamed on commit
  std::size_t n_extra_;
  std::size_t rows_ = 0;
  std::string line_;
};

}  // namespace rkse::sim
