#include "rkse/io/sample_csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "rkse/io/errors.hpp"

namespace rkse::io {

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

SampleReader::SampleReader(std::istream& in, std::string name, double resolution_um, bool skip_bad_rows)
    : in_(in), name_(std::move(name)), resolution_um_(resolution_um), skip_(skip_bad_rows) {
  std::string header;
  if (!std::getline(in_, header)) throw InputError(name_ + ":1: empty input; expected the header '" + kSampleHeader + "'");
  ++line_;
  if (!header.empty() && header.back() == '\r') header.pop_back();
  if (header != kSampleHeader)
    throw InputError(name_ + ":1: header is '" + header + "'; expected '" + kSampleHeader + "'");
}

void SampleReader::bad(const std::string& message) {
  const std::string full = name_ + ":" + std::to_string(line_) + ": " + message;
  if (!skip_) throw InputError(full);
  if (bad_rows_ == 0) first_bad_ = full;
  ++bad_rows_;
}

std::optional<Sample> SampleReader::next() {
  static const char* const names[3] = {"t_s", "y_q_um", "a_m_mps2"};
  while (std::getline(in_, buf_)) {
    ++line_;
    if (!buf_.empty() && buf_.back() == '\r') buf_.pop_back();
    std::string fields[3];
    int n = 0;
    size_t start = 0;
    while (true) {
      const size_t comma = buf_.find(',', start);
      const std::string f = buf_.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      if (n < 3) fields[n] = f;
      ++n;
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (n != 3) {
      bad(std::string("expected 3 fields (") + kSampleHeader + "), found " + std::to_string(n));
      continue;
    }
    double v[3];
    bool ok = true;
    for (int i = 0; i < 3 && ok; ++i) {
      const auto p = parse_finite(fields[i]);
      if (!p) {
        bad(std::string("field '") + names[i] + "' = '" + fields[i] + "': not a finite number");
        ok = false;
      } else {
        v[i] = *p;
      }
    }
    if (!ok) continue;
    if (last_t_ && !(v[0] > *last_t_)) {
      bad("field 't_s' = '" + fields[0] + "': time does not increase (previous row has " + std::to_string(*last_t_) + ")");
      continue;
    }
    if (!is_on_grid(v[1], resolution_um_)) {
      bad("field 'y_q_um' = '" + fields[1] + "': not a whole number of resolution steps (" +
          std::to_string(resolution_um_) + " um); does --resolution-um match the data?");
      continue;
    }
    const double c = std::round(v[1] / resolution_um_);
    if (!(std::fabs(c) < 9.0e18)) {
      bad("field 'y_q_um' = '" + fields[1] + "': count out of range");
      continue;
    }
    last_t_ = v[0];
    Sample s;
    s.t_s = v[0];
    s.y_q_um = v[1];
    s.count = static_cast<Count>(c);
    s.a_m_mps2 = v[2];
    s.line = line_;
    return s;
  }
  return std::nullopt;
}

}  // namespace rkse::io
