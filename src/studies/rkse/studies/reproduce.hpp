// `rkse reproduce`: the paper's studies from the command line, with a report.
#pragma once
#include <string>

namespace rkse::studies {

struct ReproduceOptions {
  std::string out_dir = "out";
  std::string only = "all";      // all | table3 | closed_loop | estimators | faults
  std::string scenario_path;     // default: the built-in paper scenario
  bool quick = false;            // fewer seeds and a coarser grid
  int seeds = 0;                 // 0: 24 (quick: 3)
  unsigned threads = 0;          // 0: all cores
  bool quiet = false;
  bool plots = true;             // PNG figures through /usr/bin/python3 + matplotlib
  std::string reading_path;      // the stored reading (scenarios/paper.reading.json); --calibrate rewrites it
  bool calibrate = false;        // search the reading first (minutes), then run with it
  std::string data_dir;          // where plot_reproduction.py is (<prefix>/share/rkse)
};

/// Runs the selected studies with the stored reading (or, with calibrate, the reading it finds
/// and stores) and writes DIR/table3.json, fig8.csv, fig9.csv, report.md, ... and the PNG figures.
/// Returns the number of the paper's claims (and targets) that failed.
int reproduce(const ReproduceOptions& o);

}  // namespace rkse::studies
