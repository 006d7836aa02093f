#include "rkse/sim/output.hpp"

#include "rkse/io/format.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace rkse::sim {

nlohmann::json to_json(const common::ErrorStats& s, const common::TimeWindow& w, const std::string& unit) {
  nlohmann::json j;
  j["count"] = s.count;
  j["rms"] = std::isfinite(s.rms) ? nlohmann::json(s.rms) : nlohmann::json(nullptr);
  j["max_abs"] = s.max_abs;
  j["t_max_s"] = std::isfinite(s.t_max_s) ? nlohmann::json(s.t_max_s) : nlohmann::json(nullptr);
  j["nonfinite"] = s.nonfinite;
  j["unit"] = unit;
  j["window"] = {{"begin_s", w.begin_s},
                 {"end_s", std::isfinite(w.end_s) ? nlohmann::json(w.end_s) : nlohmann::json(nullptr)}};
  return j;
}

void write_json_file(const std::string& path, const nlohmann::json& j) {
  io::AtomicFile f(path);
  f.write(j.dump(2) + "\n");
  f.commit();
}

namespace {

bool valid_name(const std::string& n) {
  if (n.empty()) return false;
  for (char c : n) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.';
    if (!ok) return false;
  }
  return true;
}

}  // namespace

const std::vector<TraceColumn>& trace_columns() {
  static const std::vector<TraceColumn> cols = {
      {"t_s", [](const Sample& s) { return s.t_s; }, nullptr},
      {"y_um", [](const Sample& s) { return s.y_um; }, nullptr},
      {"v_mps", [](const Sample& s) { return s.v_mps; }, nullptr},
      {"a_mps2", [](const Sample& s) { return s.a_mps2; }, nullptr},
      {"count", nullptr, [](const Sample& s) { return s.count; }},
      {"y_q_um", [](const Sample& s) { return s.y_q_um; }, nullptr},
      {"a_m_mps2", [](const Sample& s) { return s.a_m_mps2; }, nullptr},
      {"u_v", [](const Sample& s) { return s.u_v; }, nullptr},
      {"d_n", [](const Sample& s) { return s.d_n; }, nullptr},
      {"y_ref_um", [](const Sample& s) { return s.ref.y_um; }, nullptr},
  };
  return cols;
}

const std::vector<std::string>& TraceWriter::base_columns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const TraceColumn& c : trace_columns()) v.emplace_back(c.name);
    return v;
  }();
  return names;
}

TraceWriter::TraceWriter(const std::string& path, std::vector<std::string> extra) : file_(path), n_extra_(extra.size()) {
  std::vector<std::string> all = base_columns();
  for (const auto& n : extra) {
    if (!valid_name(n)) throw std::invalid_argument("trace column name '" + n + "': use [A-Za-z0-9_.] only");
    for (const auto& m : all)
      if (m == n) throw std::invalid_argument("trace column name '" + n + "' is used twice");
    all.push_back(n);
  }
  std::string header;
  for (std::size_t i = 0; i < all.size(); ++i) header += (i ? "," : "") + all[i];
  file_.write(header + "\n");
}

void TraceWriter::row(const Sample& s, const double* extras, std::size_t n) {
  if (n != n_extra_)
    throw std::invalid_argument("trace row with " + std::to_string(n) + " extra values, header has " +
                                std::to_string(n_extra_));
  line_.clear();
  for (const TraceColumn& c : trace_columns()) {
    if (!line_.empty()) line_ += ',';
    if (c.integer) line_ += std::to_string(c.integer(s));
    else io::append_double(line_, c.real(s));
  }
  for (std::size_t i = 0; i < n; ++i) line_ += ',', io::append_double(line_, extras[i]);
  line_ += '\n';
  file_.write(line_);
  ++rows_;
}

}  // namespace rkse::sim
