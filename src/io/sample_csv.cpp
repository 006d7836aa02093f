#include "rkse/io/sample_csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "rkse/io/errors.hpp"
#include "rkse/io/format.hpp"

namespace rkse::io {

namespace {

constexpr std::string_view kBom = "\xEF\xBB\xBF";

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// Splits a line at commas into trimmed fields (reusing `out`'s strings).
void split(const std::string& line, std::vector<std::string>& out) {
  std::size_t n = 0, start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::string_view f =
        trim(std::string_view(line).substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (n < out.size()) out[n].assign(f.data(), f.size());
    else out.emplace_back(f);
    ++n;
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  out.resize(n);
}

bool blank(const std::string& line) { return trim(line).empty(); }

std::string quoted(std::string_view s) { return "'" + escape_text(s) + "'"; }

template <class Unit, std::size_t N>
std::string choices(const std::array<Unit, N>& units) {
  std::string s;
  for (Unit u : units) s += (s.empty() ? "" : "|") + std::string(unit_name(u));
  return s;
}

template <class Unit, std::size_t N>
std::optional<Unit> parse_unit(const std::array<Unit, N>& units, std::string_view name) {
  for (Unit u : units)
    if (unit_name(u) == name) return u;
  return std::nullopt;
}

int find_column(const std::vector<std::string>& names, const std::string& want) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == want) return static_cast<int>(i);
  return -1;
}

// The column of one kind (time, position, truth): the one for `given`, or else the only one of
// the candidates present. Returns -1 when absent and not required.
// A unit given by its flag overrides the header's: when the header has another unit's column of
// the kind and only that one, its values are read in the flag's unit, the column's own unit goes to
// `header_unit` and `note` says so.
template <class Unit, std::size_t N>
int unit_column(const std::vector<std::string>& names, const std::array<Unit, N>& units, std::string (*column)(Unit),
                std::optional<Unit> given, const char* what, const char* flag, bool required, Unit& unit,
                const std::string& where, Unit* header_unit = nullptr, std::string* note = nullptr) {
  std::string all;
  for (Unit u : units) all += (all.empty() ? "" : ", ") + column(u);
  if (given) {
    unit = *given;
    if (header_unit) *header_unit = *given;
    const int c = find_column(names, column(*given));
    if (c < 0 && required) {
      int other = -1, found = 0;
      Unit other_unit = *given;
      for (Unit u : units)
        if (find_column(names, column(u)) >= 0) {
          other = find_column(names, column(u));
          other_unit = u;
          ++found;
        }
      if (found == 1 && header_unit && note) {
        *header_unit = other_unit;
        *note = "the column '" + column(other_unit) + "' is read in " + std::string(unit_name(*given)) + " (" + flag + " " +
                std::string(unit_name(*given)) + " overrides the header's unit)";
        return other;
      }
      std::string others;
      for (Unit u : units)
        if (find_column(names, column(u)) >= 0) others = "; the header has '" + column(u) + "' (" + flag + " " + std::string(unit_name(u)) + ")";
      throw InputError(where + "no column '" + column(*given) + "' (" + flag + " " + std::string(unit_name(*given)) +
                       ")" + others);
    }
    return c;
  }
  int found = -1;
  for (Unit u : units) {
    const int c = find_column(names, column(u));
    if (c < 0) continue;
    if (found >= 0)
      throw InputError(where + "two " + what + " columns, '" + names[static_cast<std::size_t>(found)] + "' and '" +
                       column(u) + "'; " + (flag ? std::string("choose one with ") + flag : std::string("keep one")));
    found = c;
    unit = u;
  }
  if (found < 0 && required) throw InputError(where + "no " + what + " column (" + all + ")");
  return found;
}

}  // namespace

std::optional<TimeUnit> parse_time_unit(std::string_view name) noexcept { return parse_unit(kTimeUnits, name); }
std::optional<PositionUnit> parse_position_unit(std::string_view name) noexcept { return parse_unit(kPositionUnits, name); }
std::string time_unit_choices() { return choices(kTimeUnits); }
std::string position_unit_choices() { return choices(kPositionUnits); }
std::string time_column(TimeUnit u) { return "t_" + std::string(unit_name(u)); }
std::string position_column(PositionUnit u) { return "y_q_" + std::string(unit_name(u)); }
std::string truth_column(PositionUnit u) { return "y_true_" + std::string(unit_name(u)); }
std::string edge_column(TimeUnit u) { return "t_edge_" + std::string(unit_name(u)); }

std::string escape_text(std::string_view text) {
  static const char* const hex = "0123456789ABCDEF";
  std::string out;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\\') out += "\\\\";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (c == '\n') out += "\\n";
    else if (c >= 0x20 && c < 0x7F) out += ch;
    else {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

std::optional<double> parse_finite(const std::string& text) {
  if (text.empty()) return std::nullopt;
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (end != begin + text.size() || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  // strtod accepts leading spaces and hex; the format is plain decimal.
  if (text.front() == ' ' || text.front() == '\t' || text.find_first_of("xX") != std::string::npos) return std::nullopt;
  return v;
}

SampleRules::SampleRules(PositionUnit position, PositionUnit truth, double resolution_um, std::string resolution_setting)
    : position_(position), truth_(truth), resolution_um_(resolution_um), resolution_setting_(std::move(resolution_setting)) {}

std::optional<SampleRules::Fault> SampleRules::accept(double t, TimeUnit time_unit, double y, double a, double y_true,
                                                      double v_true, double t_edge, Sample& out) {
  const double t_s = t / per_second(time_unit);
  if (last_t_ && !(t_s > *last_t_))
    return Fault{Field::time, "time does not increase (previous row has " + format_double(last_t_raw_) + ")"};
  const double edge_s = t_edge / per_second(time_unit);  // NaN stays NaN: no edge yet
  if (!std::isnan(edge_s)) {
    if (edge_s > t_s) return Fault{Field::edge, "the edge is later than the sample's time " + format_double(t)};
    if (last_edge_ && edge_s < *last_edge_)
      return Fault{Field::edge, "edge time goes back (previous row has " + format_double(last_edge_raw_) + ")"};
  }
  const double res = resolution_um_;
  double c = 0;
  if (position_ == PositionUnit::counts) {
    if (!is_on_grid(y, 1.0)) return Fault{Field::position, "not a whole number of counts"};
    c = std::round(y);
  } else {
    const double y_um = position_ == PositionUnit::mm ? y * 1e3 : y;
    if (!is_on_grid(y_um, res))
      return Fault{Field::position, "not a whole number of resolution steps (" + std::to_string(res) + " um); does " +
                                        resolution_setting_ + " match the data?"};
    c = std::round(y_um / res);
  }
  if (!(std::fabs(c) < 9.0e18)) return Fault{Field::position, "count out of range"};
  last_t_ = t_s;
  last_t_raw_ = t;
  if (!std::isnan(edge_s)) {
    last_edge_ = edge_s;
    last_edge_raw_ = t_edge;
  }
  out.t_edge_s = edge_s;
  out.t_s = t_s;
  out.count = static_cast<Count>(c);
  out.y_q_um = count_to_position(out.count, res);
  out.a_m_mps2 = a;
  out.y_true_um = truth_ == PositionUnit::um ? y_true : truth_ == PositionUnit::mm ? y_true * 1e3 : y_true * res;
  out.v_true_mps = v_true;
  return std::nullopt;
}

SampleReader::SampleReader(std::istream& in, std::string name, const SampleFormat& format)
    : in_(in), name_(std::move(name)), f_(format) {
  const std::string where = name_ + ":1: ";
  const std::string expected = std::string("; expected the columns ") + time_column(f_.time_unit.value_or(TimeUnit::s)) +
                               ", " + position_column(f_.position_unit.value_or(PositionUnit::um)) + ", " +
                               kAccelColumn + " in any order";
  std::string header;
  if (!std::getline(in_, header)) throw InputError(where + "empty input" + expected);
  ++line_;
  if (header.compare(0, kBom.size(), kBom) == 0) header.erase(0, kBom.size());
  if (!header.empty() && header.back() == '\r') header.pop_back();
  split(header, names_);
  const std::string in_header = " in the header " + quoted(header) + expected;
  for (std::size_t i = 0; i < names_.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (names_[i] == names_[j] && !names_[i].empty())
        throw InputError(where + "column " + quoted(names_[i]) + " appears twice (fields " + std::to_string(j + 1) +
                         " and " + std::to_string(i + 1) + ")");
  try {
    std::string note_t, note_y;
    PositionUnit header_y = PositionUnit::um;
    col_t_ = unit_column(names_, kTimeUnits, time_column, f_.time_unit, "time", "--time-unit", true, time_unit_, where,
                         &header_time_unit_, &note_t);
    if (!f_.time_unit) header_time_unit_ = time_unit_;
    col_y_ = unit_column(names_, kPositionUnits, position_column, f_.position_unit, "position", "--position-unit", true,
                         position_unit_, where, &header_y, &note_y);
    for (const std::string* n : {&note_t, &note_y})
      if (!n->empty()) notes_.push_back(*n);
    col_y_true_ = unit_column(names_, kPositionUnits, truth_column, std::optional<PositionUnit>(), "truth",
                              nullptr, false, truth_unit_, where);
  } catch (const InputError& e) {
    throw InputError(e.what() + in_header);
  }
  col_a_ = find_column(names_, kAccelColumn);
  if (col_a_ < 0) throw InputError(where + "no column '" + kAccelColumn + "'" + in_header);
  col_v_true_ = find_column(names_, kTrueVelocityColumn);
  // The edge column is named in the time column's own unit (read in the time's unit).
  col_edge_ = find_column(names_, edge_column(header_time_unit_));
  for (TimeUnit u : kTimeUnits)
    if (u != header_time_unit_ && find_column(names_, edge_column(u)) >= 0)
      throw InputError(where + "column '" + edge_column(u) + "' is not in the unit of the time column '" +
                       time_column(header_time_unit_) + "' (name it '" + edge_column(header_time_unit_) + "')" + in_header);
  const bool counts = position_unit_ == PositionUnit::counts || (has_y_true() && truth_unit_ == PositionUnit::counts);
  if (counts && !f_.resolution_given)
    throw InputError(where + "positions in counts need the encoder resolution: give --resolution-um");
  rules_.emplace(position_unit_, truth_unit_, f_.resolution_um, "--resolution-um");
}

std::string SampleReader::time_field(std::uint64_t line) const {
  return name_ + ":" + std::to_string(line) + ": field '" + time_column_name() + "': ";
}

std::string SampleReader::time_unit_hint() const {
  return "; are the times in another unit? (--time-unit " + time_unit_choices() + ", now " +
         std::string(unit_name(time_unit_)) + ")";
}

void SampleReader::bad(std::uint64_t line, const std::string& message) {
  const std::string full = name_ + ":" + std::to_string(line) + ": " + message;
  if (!f_.skip_bad_rows) throw InputError(full);
  if (bad_rows_ == 0) first_bad_ = full;
  ++bad_rows_;
}

std::optional<Sample> SampleReader::next() {
  while (std::getline(in_, buf_)) {
    ++line_;
    if (!buf_.empty() && buf_.back() == '\r') buf_.pop_back();
    if (blank(buf_)) {  // allowed at the end only: judged when a row follows
      if (blank_count_++ == 0) blank_first_ = line_;
      continue;
    }
    if (blank_count_ > 0) {
      const std::uint64_t n = blank_count_;
      blank_count_ = 0;
      bad(blank_first_, "blank line inside the data (blank lines are allowed only at the end)");
      bad_rows_ += n - 1;
    }
    split(buf_, fields_);
    if (fields_.size() != names_.size()) {
      bad(line_, "expected " + std::to_string(names_.size()) + " fields (as the header), found " +
                     std::to_string(fields_.size()));
      continue;
    }
    auto number = [&](int col, double& v) {
      const std::string& text = fields_[static_cast<std::size_t>(col)];
      const auto p = parse_finite(text);
      if (!p) {
        bad(line_, "field '" + names_[static_cast<std::size_t>(col)] + "' = " + quoted(text) + ": not a finite number");
        return false;
      }
      v = *p;
      return true;
    };
    double t = 0, y = 0, a = 0, yt = 0, vt = 0, te = std::numeric_limits<double>::quiet_NaN();
    if (!number(col_t_, t) || !number(col_y_, y) || !number(col_a_, a)) continue;
    if (has_y_true() && !number(col_y_true_, yt)) continue;
    if (has_v_true() && !number(col_v_true_, vt)) continue;
    // An empty edge field: no edge captured yet.
    if (has_edge() && !fields_[static_cast<std::size_t>(col_edge_)].empty() && !number(col_edge_, te)) continue;
    Sample s;
    if (auto fault = rules_->accept(t, time_unit_, y, a, yt, vt, te, s)) {
      const int col = fault->field == SampleRules::Field::time ? col_t_ : fault->field == SampleRules::Field::edge ? col_edge_ : col_y_;
      bad(line_, "field '" + names_[static_cast<std::size_t>(col)] + "' = " + quoted(fields_[static_cast<std::size_t>(col)]) +
                     ": " + fault->reason);
      continue;
    }
    s.line = line_;
    return s;
  }
  return std::nullopt;
}

SampleArrays::SampleArrays(const Columns& columns, double resolution_um, std::string resolution_setting)
    : c_(columns), rules_(PositionUnit::um, PositionUnit::um, resolution_um, std::move(resolution_setting)) {}

std::optional<Sample> SampleArrays::next() {
  if (k_ >= c_.size) return std::nullopt;
  const std::size_t k = k_++;
  const double t = c_.t_s[k], y = c_.y_q_um[k], a = c_.a_m_mps2[k];
  const double yt = c_.y_true_um ? c_.y_true_um[k] : 0, vt = c_.v_true_mps ? c_.v_true_mps[k] : 0;
  const double te = c_.t_edge_s ? c_.t_edge_s[k] : std::numeric_limits<double>::quiet_NaN();
  // The message (built only for a bad sample): "y_q_um[12] = 3.5: why".
  const auto fail = [&](int column, const std::string& why) {
    const std::pair<std::string, double> values[] = {{time_column(TimeUnit::s), t}, {position_column(PositionUnit::um), y},
                                                     {kAccelColumn, a}, {truth_column(PositionUnit::um), yt},
                                                     {kTrueVelocityColumn, vt}, {edge_column(TimeUnit::s), te}};
    for (int i = 0; i < 6; ++i)
      if (column == i || (column < 0 && !std::isfinite(values[i].second)))
        throw InputError(values[i].first + "[" + std::to_string(k) + "] = " + format_double(values[i].second) + ": " + why);
  };
  if (!(std::isfinite(t) && std::isfinite(y) && std::isfinite(a) && std::isfinite(yt) && std::isfinite(vt)))
    fail(-1, "not a finite number");
  if (std::isinf(te)) fail(5, "not a finite number (NaN: no edge yet)");
  Sample s;
  if (auto fault = rules_.accept(t, TimeUnit::s, y, a, yt, vt, te, s))
    fail(fault->field == SampleRules::Field::time ? 0 : fault->field == SampleRules::Field::edge ? 5 : 1, fault->reason);
  s.line = k;
  return s;
}

std::string SampleArrays::time_field(std::uint64_t line) const {
  return time_column(TimeUnit::s) + "[" + std::to_string(line) + "]: ";
}

std::string SampleArrays::time_unit_hint() const { return "; are the times in seconds?"; }

}  // namespace rkse::io
