// The helpers every study's report uses, once: number formatting for markdown, the paper's
// claims table, JSON numbers that may be NaN, and the one way a study writes a file (atomically).
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "rkse/studies/seeds.hpp"

namespace rkse::studies::report {

/// Fixed-point with prec decimals; "n/a" for NaN or Inf.
std::string fmt(double v, int prec = 3);
/// Three significant digits (std::setprecision(3)); "n/a" for NaN or Inf.
std::string fmt_g(double v);
/// Relative difference "+12.3%" of mine against paper.
std::string pct(double mine, double paper);
/// "mean ± std" with prec decimals.
std::string pm(const SeedSpread& s, int prec = 3);

/// A finite number, or null.
nlohmann::json num(double v);
/// {"mean", "std", "min", "max", "n"}.
nlohmann::json spread_json(const SeedSpread& s);

/// One of the paper's claims and whether the study finds it.
struct Claim {
  std::string text;
  bool holds = false;
  std::string detail;  // where it does not hold
};
/// | claim | holds | where not | rows.
void claims_table(std::ostream& md, const std::vector<Claim>& claims);
nlohmann::json claims_json(const std::vector<Claim>& claims);
int failed_claims(const std::vector<Claim>& claims);

/// Writes text to p through io::AtomicFile (a temporary renamed into place when complete).
void write_file(const std::filesystem::path& p, const std::string& text);

}  // namespace rkse::studies::report
