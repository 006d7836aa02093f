#pragma once
#include <stdexcept>
#include <string>

namespace rkse::io {

/// Bad input from outside (a file, a line, a field). what() is one line naming where and what.
/// The CLI maps it to exit code 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace rkse::io
