// Typed errors of the design layer: every message names the parameter and its value.
#pragma once
#include <sstream>
#include <stdexcept>
#include <string>

namespace rkse::design {

class DesignError : public std::invalid_argument {
 public:
  DesignError(std::string parameter, const std::string& message)
      : std::invalid_argument(parameter + ": " + message), parameter_(std::move(parameter)) {}
  const std::string& parameter() const noexcept { return parameter_; }

 private:
  std::string parameter_;
};

/// "name = value: must be ..." helpers used by every validating function.
inline std::string format_value(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}
void require_finite(const std::string& name, double value);
void require_positive(const std::string& name, double value);
void require_nonnegative(const std::string& name, double value);
void require_in_range(const std::string& name, double value, double lo, double hi);

}  // namespace rkse::design
