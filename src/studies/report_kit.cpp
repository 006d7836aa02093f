#include "rkse/studies/report_kit.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "rkse/io/atomic_file.hpp"

namespace rkse::studies::report {

std::string fmt(double v, int prec) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s << std::fixed << std::setprecision(prec) << v;
  return s.str();
}

std::string fmt_g(double v) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s << std::setprecision(3) << v;
  return s.str();
}

std::string pct(double mine, double paper) { return (mine >= paper ? "+" : "") + fmt(100.0 * (mine - paper) / paper, 1) + "%"; }

std::string pm(const SeedSpread& s, int prec) { return fmt(s.mean, prec) + " ± " + fmt(s.std, prec); }

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json spread_json(const SeedSpread& s) {
  return {{"mean", num(s.mean)}, {"std", num(s.std)}, {"min", num(s.min)}, {"max", num(s.max)}, {"n", s.n}};
}

void claims_table(std::ostream& md, const std::vector<Claim>& claims) {
  md << "| claim | holds | where not |\n|---|---|---|\n";
  for (const Claim& c : claims) md << "| " << c.text << " | " << (c.holds ? "yes" : "**no**") << " | " << c.detail << " |\n";
}

nlohmann::json claims_json(const std::vector<Claim>& claims) {
  nlohmann::json j = nlohmann::json::array();
  for (const Claim& c : claims) j.push_back({{"claim", c.text}, {"holds", c.holds}, {"where_not", c.detail}});
  return j;
}

int failed_claims(const std::vector<Claim>& claims) {
  int n = 0;
  for (const Claim& c : claims) n += !c.holds;
  return n;
}

void write_file(const std::filesystem::path& p, const std::string& text) {
  io::AtomicFile f(p.string());
  f.stream() << text;
  f.commit();
}

}  // namespace rkse::studies::report
