// The project's one number-to-text conversion: shortest round-trip decimal (std::to_chars), the
// same text on every platform; "nan", "inf", "-inf" for non-finite values.
#pragma once
#include <charconv>
#include <cmath>
#include <string>

namespace rkse::io {

inline void append_double(std::string& out, double x) {
  if (std::isnan(x)) {
    out += "nan";
    return;
  }
  if (std::isinf(x)) {
    out += x > 0 ? "inf" : "-inf";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, r.ptr);
}

inline std::string format_double(double x) {
  std::string s;
  append_double(s, x);
  return s;
}

}  // namespace rkse::io
