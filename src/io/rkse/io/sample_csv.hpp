// Streaming reader for logs of encoder and accelerometer samples, one row per sample (rkse
// replay's input; docs/estimators.md "Replay"). Columns are found by name in the header, in any
// order; other columns are ignored. A column's name carries its unit:
//   time       t_s | t_ms | t_us                  (required, one of them)
//   position   y_q_um | y_q_mm | y_q_counts        (required, one of them; counts need the resolution)
//   accel      a_m_mps2                            (required)
//   truth      y_true_um | y_true_mm | y_true_counts, v_true_mps   (optional)
// The time and position units are given (SampleFormat) or, when not given, taken from the one
// column of that kind in the header. Accepted: a UTF-8 byte-order mark, CRLF line ends, spaces and
// tabs around fields, blank lines at the end. Times strictly increase; y_q is a whole number of
// resolution steps (within 1e-6 of a step). Every violation is an InputError
// "FILE:LINE: field 'NAME' = 'TEXT': ..." unless skip_bad_rows, which skips and counts. Texts from
// the file are quoted with invisible characters escaped (escape_text).
#pragma once
#include <array>
#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rkse/quantizer.hpp"

namespace rkse::io {

enum class TimeUnit { s, ms, us };
enum class PositionUnit { um, mm, counts };

inline constexpr std::array<TimeUnit, 3> kTimeUnits{TimeUnit::s, TimeUnit::ms, TimeUnit::us};
inline constexpr std::array<PositionUnit, 3> kPositionUnits{PositionUnit::um, PositionUnit::mm, PositionUnit::counts};

constexpr std::string_view unit_name(TimeUnit u) noexcept {
  return u == TimeUnit::s ? "s" : u == TimeUnit::ms ? "ms" : "us";
}
constexpr std::string_view unit_name(PositionUnit u) noexcept {
  return u == PositionUnit::um ? "um" : u == PositionUnit::mm ? "mm" : "counts";
}
/// Time values in this unit per second.
constexpr double per_second(TimeUnit u) noexcept { return u == TimeUnit::s ? 1.0 : u == TimeUnit::ms ? 1e3 : 1e6; }
std::optional<TimeUnit> parse_time_unit(std::string_view name) noexcept;
std::optional<PositionUnit> parse_position_unit(std::string_view name) noexcept;
/// "s|ms|us", "um|mm|counts": for flag help and messages.
std::string time_unit_choices();
std::string position_unit_choices();

inline constexpr const char* kAccelColumn = "a_m_mps2";
inline constexpr const char* kTrueVelocityColumn = "v_true_mps";
std::string time_column(TimeUnit u);          // "t_" + unit
std::string position_column(PositionUnit u);  // "y_q_" + unit
std::string truth_column(PositionUnit u);     // "y_true_" + unit

/// The default header (units s and um): "t_s,y_q_um,a_m_mps2".
inline constexpr const char* kSampleHeader = "t_s,y_q_um,a_m_mps2";

struct SampleFormat {
  std::optional<TimeUnit> time_unit;          // nullopt: the header's time column decides
  std::optional<PositionUnit> position_unit;  // nullopt: the header's position column decides
  double resolution_um = 10;                  // Delta
  bool resolution_given = true;               // false: a default; positions in counts refuse it
  bool skip_bad_rows = false;
};

struct Sample {
  double t_s = 0;
  double y_q_um = 0;
  Count count = 0;  // y_q_um / resolution, exact
  double a_m_mps2 = 0;
  double y_true_um = 0, v_true_mps = 0;  // when the log has those columns (has_y_true, has_v_true)
  std::uint64_t line = 0;
};

class SampleReader {
 public:
  /// Reads and checks the header. Throws InputError naming FILE:1.
  SampleReader(std::istream& in, std::string name, const SampleFormat& format);
  /// Next valid sample, or nullopt at the end of the input.
  std::optional<Sample> next();
  std::uint64_t bad_rows() const { return bad_rows_; }
  /// The first bad row's message (for the report when rows were skipped).
  const std::string& first_bad() const { return first_bad_; }
  const std::string& name() const { return name_; }
  TimeUnit time_unit() const { return time_unit_; }
  PositionUnit position_unit() const { return position_unit_; }
  /// Header name of the time column (for messages about times).
  const std::string& time_column_name() const { return names_[col_t_]; }
  bool has_y_true() const { return col_y_true_ >= 0; }
  bool has_v_true() const { return col_v_true_ >= 0; }

 private:
  void bad(std::uint64_t line, const std::string& message);
  std::istream& in_;
  std::string name_;
  SampleFormat f_;
  TimeUnit time_unit_ = TimeUnit::s;
  PositionUnit position_unit_ = PositionUnit::um, truth_unit_ = PositionUnit::um;
  std::vector<std::string> names_, fields_;
  int col_t_ = -1, col_y_ = -1, col_a_ = -1, col_y_true_ = -1, col_v_true_ = -1;
  std::uint64_t line_ = 0, bad_rows_ = 0, blank_first_ = 0, blank_count_ = 0;
  std::optional<double> last_t_;
  double last_t_raw_ = 0;
  std::string first_bad_, buf_;
};

/// Strict decimal parse of one field: the whole text must be a finite number.
/// Returns nullopt otherwise.
std::optional<double> parse_finite(const std::string& text);

/// The text with every byte that is not printable ASCII (and the backslash) written as an escape
/// (\r, \t, \xEF ...): two texts that print alike are alike. For quoting file contents in messages.
std::string escape_text(std::string_view text);

}  // namespace rkse::io
