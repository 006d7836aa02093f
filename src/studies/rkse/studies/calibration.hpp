// The reading of Section V.C (what the paper leaves open) and how it was chosen: the candidate
// readings, their score against all five rows of Table III, the leave-one-out check of how well a
// reading chosen on four rows predicts the fifth, and the stored reading file
// (scenarios/paper.reading.toml) that `rkse reproduce` runs and `rkse reproduce --calibrate`
// rewrites. docs/reproduction.md, "The reading".
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rkse/studies/estimation_study.hpp"

namespace rkse::studies {

/// Table III of the paper, one row per amplitude r.
struct PaperRow {
  double r, rkse_rms, rkse_bw, sse_rms, sse_bw, q_rms, rkse_max, sse_max, q_max;
};
const std::vector<PaperRow>& paper_table3();

/// The five numbers of one row that a reading is scored on: RKSE, SSE and quantizer RMS, RKSE and
/// SSE best bandwidth; log-ratio to the paper, squared, averaged.
double row_score(const RowResult& row, const std::vector<double>& grid, const PaperRow& paper);
/// The mean of row_score over the rows given (indices into rows / paper_table3()).
double score(const std::vector<RowResult>& rows, const std::vector<double>& grid, const std::vector<std::size_t>& which);

/// The readings searched: estimator period 1 or 50 us, noise period 1 or 50 us, sensor filter off
/// or first order, PID pole 100/150/200/300 Hz, friction on or off, the PID's feed-forward on or
/// off, the first saturation reset at t = 0 or at T; estimators from zero, the accelerometer
/// unclipped, RMS over the paper's 0.1 s run.
std::vector<Reading> candidate_readings();

struct CalibrationConfig {
  SweepConfig sweep;                  // base scenario, r_um (all five rows), run options
  int stage1_seeds = 2;               // every candidate
  std::vector<double> stage1_grid;    // empty: log_grid(5, 800, 8)
  std::size_t stage2_count = 8;       // the best again with
  int stage2_seeds = 6;               // more seeds and
  std::vector<double> stage2_grid;    // a finer grid (empty: log_grid(5, 800, 16))
  std::vector<Reading> candidates;    // empty: candidate_readings()
};

struct Candidate {
  Reading reading;
  int stage = 1;                      // 2: re-run with stage-2 seeds and grid
  double score = 0;                   // over all five rows, of its last stage
  std::vector<double> row_scores;     // per row
  std::vector<RowResult> rows;        // of its last stage
  std::vector<double> grid;
};

/// For each row left out: the reading chosen on the other four (among every candidate, each with
/// the numbers of its last stage) and its numbers on the row left out.
struct LeaveOneOut {
  double r_um = 0;
  std::size_t chosen = 0;             // index into CalibrationResult::candidates
  double score_without = 0;           // on the other four rows
  double row_score = 0;               // on the row left out
  double rkse_rms_um = 0, sse_rms_um = 0, quantizer_rms_um = 0, rkse_bw_hz = 0, sse_bw_hz = 0;
};

struct CalibrationResult {
  std::vector<Candidate> candidates;  // in the order of the candidates searched
  std::size_t chosen = 0;             // the stage-2 candidate with the lowest score
  std::vector<LeaveOneOut> leave_one_out;
  int stage1_seeds = 0, stage2_seeds = 0;
  std::size_t stage1_points = 0, stage2_points = 0;
};

CalibrationResult calibrate(const CalibrationConfig& cfg);

/// The stored reading: what `rkse reproduce` runs, with the score that chose it.
struct StoredReading {
  Reading reading;
  double score = 0;                   // over the five rows (stage 2)
  int seeds = 0;                      // of the calibration's stage 2
  std::size_t candidates = 0;
  std::string note;                   // free text (the command that wrote it)
  nlohmann::json leave_one_out = nlohmann::json::array();  // calibration_json's, kept for the report
};
/// The calibration's JSON (calibration.json: every candidate, its row scores, the leave-one-out).
nlohmann::json calibration_json(const CalibrationResult& r);
/// The leave-one-out rows of calibration_json.
nlohmann::json leave_one_out_json(const CalibrationResult& r);
/// Reads a reading file (TOML, [reading] and [calibration]); errors name file:line:key
/// (sim::ScenarioError, as the scenario loader's).
StoredReading load_reading_file(const std::string& path);
/// Writes it atomically.
void save_reading_file(const std::string& path, const StoredReading& r);

}  // namespace rkse::studies
