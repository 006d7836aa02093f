// Streaming reader for logs of encoder and accelerometer samples, one row per sample:
//   t_s,y_q_um,a_m_mps2
// Times strictly increase; y_q is a whole number of resolution steps (within 1e-6 of a step).
// Every violation is an InputError "FILE:LINE: ..." unless skip_bad_rows, which skips and counts.
#pragma once
#include <cstdint>
#include <istream>
#include <optional>
#include <string>

#include "rkse/quantizer.hpp"

namespace rkse::io {

inline constexpr const char* kSampleHeader = "t_s,y_q_um,a_m_mps2";

struct Sample {
  double t_s = 0;
  double y_q_um = 0;
  Count count = 0;  // y_q_um / resolution, exact
  double a_m_mps2 = 0;
  std::uint64_t line = 0;
};

class SampleReader {
 public:
  SampleReader(std::istream& in, std::string name, double resolution_um, bool skip_bad_rows);
  /// Next valid sample, or nullopt at the end of the input.
  std::optional<Sample> next();
  std::uint64_t bad_rows() const { return bad_rows_; }
  /// The first bad row's message (for the report when rows were skipped).
  const std::string& first_bad() const { return first_bad_; }

 private:
  void bad(const std::string& message);
  std::istream& in_;
  std::string name_;
  double resolution_um_;
  bool skip_;
  std::uint64_t line_ = 0, bad_rows_ = 0;
  std::optional<double> last_t_;
  std::string first_bad_, buf_;
};

/// Strict decimal parse of one field: the whole text must be a finite number.
/// Returns nullopt otherwise.
std::optional<double> parse_finite(const std::string& text);

}  // namespace rkse::io
