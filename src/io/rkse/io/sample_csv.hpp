// Streaming reader for logs of encoder and accelerometer samples, one row per sample (rkse
// replay's input; docs/estimators.md "Replay"), and the same samples from arrays in memory
// (SampleArrays, for the Python module): both are a SampleSource and obey SampleRules. Columns are found by name in the header, in any
// order; other columns are ignored. A column's name carries its unit:
//   time       t_s | t_ms | t_us                  (required, one of them)
//   position   y_q_um | y_q_mm | y_q_counts        (required, one of them; counts need the resolution)
//   accel      a_m_mps2                            (required)
//   truth      y_true_um | y_true_mm | y_true_counts, v_true_mps   (optional)
//   edge       t_edge_<the time column's unit>    (optional: the time of the latest count change,
//                                                   a timer capture; an empty field: none given)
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
#include <limits>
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
std::string edge_column(TimeUnit u);          // "t_edge_" + unit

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
  double t_edge_s = std::numeric_limits<double>::quiet_NaN();  // latest edge time (has_edge); NaN: none yet
  std::uint64_t line = 0;
};

/// The rules of a sample, whatever its source (SampleReader, SampleArrays): times strictly
/// increase; the position is a whole number of resolution steps (of counts, for counts) within 1e-6
/// of a step and inside the count range.
class SampleRules {
 public:
  /// resolution_setting names the resolution's setting in messages ("--resolution-um").
  SampleRules(PositionUnit position, PositionUnit truth, double resolution_um, std::string resolution_setting);
  enum class Field { time, position, edge };
  struct Fault {
    Field field;
    std::string reason;  // "time does not increase (previous row has 0.1)"
  };
  /// The sample of these values (t and t_edge in `time_unit`, y in the position unit, y_true in
  /// the truth unit; t_edge NaN for none), or why not. `out` is written and the time remembered
  /// only for a valid sample. An edge time after t, or before the previous edge time, is a fault.
  std::optional<Fault> accept(double t, TimeUnit time_unit, double y, double a, double y_true, double v_true,
                              double t_edge, Sample& out);

 private:
  PositionUnit position_, truth_;
  double resolution_um_;
  std::string resolution_setting_;
  std::optional<double> last_t_, last_edge_;
  double last_t_raw_ = 0, last_edge_raw_ = 0;
};

/// Where the replay's samples come from (studies::replay): a CSV log or arrays in memory.
class SampleSource {
 public:
  virtual ~SampleSource() = default;
  /// Next valid sample, or nullopt at the end. A bad one throws InputError naming it and its
  /// field (or, where the source skips bad rows, is counted).
  virtual std::optional<Sample> next() = 0;
  virtual TimeUnit time_unit() const = 0;
  virtual PositionUnit position_unit() const = 0;
  virtual bool has_y_true() const = 0;
  virtual bool has_v_true() const = 0;
  /// The log has edge times (Sample::t_edge_s).
  virtual bool has_edge() const = 0;
  /// The start of a message about the time of the sample at `line` (Sample::line):
  /// "log.csv:12: field 't_s': ", "t_s[11]: ".
  virtual std::string time_field(std::uint64_t line) const = 0;
  /// The end of a message about an implausible period: which unit to check.
  virtual std::string time_unit_hint() const = 0;
  /// What the source decided that the user should know (a unit flag overriding the header's).
  virtual std::vector<std::string> notes() const { return {}; }
  /// Bad rows skipped, and the first one's message.
  virtual std::uint64_t bad_rows() const { return 0; }
  virtual std::string first_bad() const { return {}; }
};

class SampleReader final : public SampleSource {
 public:
  /// Reads and checks the header. Throws InputError naming FILE:1.
  SampleReader(std::istream& in, std::string name, const SampleFormat& format);
  /// Next valid sample, or nullopt at the end of the input.
  std::optional<Sample> next() override;
  std::uint64_t bad_rows() const override { return bad_rows_; }
  /// The first bad row's message (for the report when rows were skipped).
  std::string first_bad() const override { return first_bad_; }
  const std::string& name() const { return name_; }
  TimeUnit time_unit() const override { return time_unit_; }
  std::vector<std::string> notes() const override { return notes_; }
  PositionUnit position_unit() const override { return position_unit_; }
  /// Header name of the time column (for messages about times).
  const std::string& time_column_name() const { return names_[col_t_]; }
  bool has_y_true() const override { return col_y_true_ >= 0; }
  bool has_v_true() const override { return col_v_true_ >= 0; }
  bool has_edge() const override { return col_edge_ >= 0; }
  std::string time_field(std::uint64_t line) const override;
  std::string time_unit_hint() const override;

 private:
  void bad(std::uint64_t line, const std::string& message);
  std::istream& in_;
  std::string name_;
  SampleFormat f_;
  TimeUnit time_unit_ = TimeUnit::s, header_time_unit_ = TimeUnit::s;  // the values' unit; the time column's name's
  std::vector<std::string> notes_;
  PositionUnit position_unit_ = PositionUnit::um, truth_unit_ = PositionUnit::um;
  std::vector<std::string> names_, fields_;
  int col_t_ = -1, col_y_ = -1, col_a_ = -1, col_y_true_ = -1, col_v_true_ = -1, col_edge_ = -1;
  std::uint64_t line_ = 0, bad_rows_ = 0, blank_first_ = 0, blank_count_ = 0;
  std::optional<SampleRules> rules_;
  std::string first_bad_, buf_;
};

/// Samples in memory, one array per column of the log (units s, um, m/s^2; the truth arrays
/// optional): the Python module's rkse.replay. Every value must be finite; the samples obey
/// SampleRules. A bad one throws InputError "y_q_um[12] = 3.5: not a whole number ...". Sample::line
/// is the index. The arrays must outlive the object.
class SampleArrays final : public SampleSource {
 public:
  struct Columns {
    const double* t_s = nullptr;
    const double* y_q_um = nullptr;
    const double* a_m_mps2 = nullptr;
    const double* y_true_um = nullptr;   // nullptr: no truth
    const double* v_true_mps = nullptr;  // nullptr: no velocity truth
    const double* t_edge_s = nullptr;    // nullptr: no edge times; NaN entries: no edge yet
    std::size_t size = 0;
  };
  SampleArrays(const Columns& columns, double resolution_um, std::string resolution_setting);
  std::optional<Sample> next() override;
  TimeUnit time_unit() const override { return TimeUnit::s; }
  PositionUnit position_unit() const override { return PositionUnit::um; }
  bool has_y_true() const override { return c_.y_true_um != nullptr; }
  bool has_v_true() const override { return c_.v_true_mps != nullptr; }
  bool has_edge() const override { return c_.t_edge_s != nullptr; }
  std::string time_field(std::uint64_t line) const override;
  std::string time_unit_hint() const override;

 private:
  Columns c_;
  SampleRules rules_;
  std::size_t k_ = 0;
};

/// Strict decimal parse of one field: the whole text must be a finite number.
/// Returns nullopt otherwise.
std::optional<double> parse_finite(const std::string& text);

/// The text with every byte that is not printable ASCII (and the backslash) written as an escape
/// (\r, \t, \xEF ...): two texts that print alike are alike. For quoting file contents in messages.
std::string escape_text(std::string_view text);

}  // namespace rkse::io
