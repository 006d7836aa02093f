// Writes the C headers of the two test designs (spec.hpp) with rkse::io::emit_c_header:
// gen_headers DIR -> DIR/rkse_ctest_{a,b}_{f,d}.h
#include <cstdio>
#include <fstream>
#include <string>

#include "rkse/io/emit_c.hpp"
#include "spec.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: gen_headers DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  const rkse::design::ServoDesign a = rkse::capi_test::design_a(), b = rkse::capi_test::design_b();
  const rkse::GuardConfig<double> guard_a = rkse::capi_test::guard_a().config;
  struct Out {
    const char* name;
    const rkse::design::ServoDesign* d;
    bool use_float;
  } outs[] = {{"rkse_ctest_a_f", &a, true}, {"rkse_ctest_a_d", &a, false}, {"rkse_ctest_b_f", &b, true}, {"rkse_ctest_b_d", &b, false}};
  for (const Out& o : outs) {
    const std::string path = dir + "/" + o.name + ".h";
    std::ofstream f(path);
    rkse::io::emit_c_header(*o.d, o.use_float, f, o.name, "tests/capi/gen_headers", o.d == &a ? &guard_a : nullptr);
    f.close();
    if (!f) {
      std::fprintf(stderr, "gen_headers: cannot write %s\n", path.c_str());
      return 1;
    }
  }
  return 0;
}
