// libFuzzer target: the sample CSV reader (rkse replay's input) on arbitrary bytes. Every input
// must either parse or raise io::InputError with a one-line, printable message; nothing else may
// escape.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "rkse/io/errors.hpp"
#include "rkse/io/sample_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (bool skip : {false, true}) {
    std::istringstream in(text);
    try {
      rkse::io::SampleFormat f;
      f.skip_bad_rows = skip;
      rkse::io::SampleReader r(in, "fuzz", f);
      double last_t = -1e300;
      while (auto s = r.next()) {
        if (!(s->t_s > last_t)) __builtin_trap();  // times must increase strictly
        last_t = s->t_s;
      }
    } catch (const rkse::io::InputError& e) {
      // One line, printable: texts from the input are quoted with invisible bytes escaped.
      for (const char c : std::string(e.what()))
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7E) __builtin_trap();
    }
  }
  return 0;
}
