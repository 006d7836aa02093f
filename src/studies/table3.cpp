#include "rkse/studies/table3.hpp"

namespace rkse::studies {

Table3Result run_table3(const Table3Config& cfg) {
  Table3Result r;
  r.cfg = cfg;
  SweepConfig s = cfg.sweep;
  s.other_form = true;             // the other discrete form on the same data (at 1 us they agree)
  s.steady_window = cfg.steady;    // the steady state after the paper's run
  r.rows = run_estimation_sweep(s, cfg.reading.reading);
  r.cfg.sweep = s;
  const std::vector<double>& g = s.bandwidths_hz;
  const RowResult& first = r.rows.front();
  r.trace = run_trace(s, cfg.reading.reading, first.r_um, first.rkse.best_bandwidth_hz(g), first.sse.best_bandwidth_hz(g),
                      s.first_seed);
  return r;
}

}  // namespace rkse::studies
