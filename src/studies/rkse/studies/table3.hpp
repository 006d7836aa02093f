// Table III, Fig. 8 and Fig. 9 of Section V.C with the stored reading: compute (run_table3) and
// report (write_table3_outputs, table3_report.cpp).
#pragma once
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "rkse/studies/calibration.hpp"
#include "rkse/studies/estimation_study.hpp"

namespace rkse::studies {

struct Table3Config {
  SweepConfig sweep;                  // base, r_um, seeds, grid, run options (other_form, steady set by run_table3)
  StoredReading reading;              // scenarios/paper.reading.json
  common::TimeWindow steady{0.1, 0.2};   // the steady-state comparison (after the paper's 0.1 s run)
  std::string scenario_name;          // for the report
  std::string command;                // the command line, for the report
  bool quick = false;
};

struct Table3Result {
  Table3Config cfg;
  std::vector<RowResult> rows;        // one per r: both forms, three windows
  std::vector<TraceRow> trace;        // Fig. 9: r = first r, best bandwidths, first seed
};

Table3Result run_table3(const Table3Config& cfg);

/// Writes DIR/table3.json, fig8.csv, fig9.csv and appends the report section to md. Returns the
/// number of the paper's claims (and of the targets) that do not hold.
int write_table3_outputs(const Table3Result& r, const std::filesystem::path& dir, std::ostream& md);

}  // namespace rkse::studies
