#include "rkse/sim/toml_keys.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "rkse/io/format.hpp"

namespace rkse::sim::toml_keys {

namespace {

// TOML 1.0 forbids control characters other than tab (and CR/LF as line ends) everywhere.
// toml++ 3.3 asserts on some control characters inside table headers and reaches
// __builtin_unreachable on some non-ASCII text in bare keys and in strings (all found by
// tests/fuzz; regression tests in tests/sim), so control characters are rejected everywhere and
// non-ASCII text everywhere but in comments (where "um" may be written "\u00b5m"), with the
// line, before the parser sees them. Scenario keys and values are ASCII.
void reject_unsafe_bytes(std::string_view text, const std::string& src) {
  enum class In { code, comment, basic, literal, ml_basic, ml_literal } in = In::code;
  int line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto b = static_cast<unsigned char>(text[i]);
    const bool multiline = in == In::ml_basic || in == In::ml_literal;
    if ((b < 0x20 && b != '\t' && b != '\r' && b != '\n') || b == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", b);
      throw ScenarioError(src + ":" + std::to_string(line) + ": control character " + hex + " is not allowed in TOML", src,
                          line, "");
    }
    if (b == '\n') {
      ++line;
      if (!multiline) in = In::code;
      continue;
    }
    const auto starts = [&](const char* tok) { return text.substr(i, std::strlen(tok)) == tok; };
    if (b >= 0x80 && in != In::comment)
      throw ScenarioError(src + ":" + std::to_string(line) + ": non-ASCII character outside a comment (scenario files are ASCII)",
                          src, line, "");
    switch (in) {
      case In::code:
        if (b == '#') in = In::comment;
        else if (starts("\"\"\"")) { in = In::ml_basic; i += 2; }
        else if (starts("\'\'\'")) { in = In::ml_literal; i += 2; }
        else if (b == '"') in = In::basic;
        else if (b == '\'') in = In::literal;
        break;
      case In::comment: break;
      case In::basic:
        if (b == '\\') ++i;
        else if (b == '"') in = In::code;
        break;
      case In::literal:
        if (b == '\'') in = In::code;
        break;
      case In::ml_basic:
        if (b == '\\') ++i;
        else if (starts("\"\"\"")) { in = In::code; i += 2; }
        break;
      case In::ml_literal:
        if (starts("\'\'\'")) { in = In::code; i += 2; }
        break;
    }
  }
}

const char* type_name(Kind k) {
  switch (k) {
    case Kind::real: return "a number";
    case Kind::integer: return "an integer";
    case Kind::boolean: return "a boolean";
    case Kind::choice: return "a string";
    case Kind::text: return "a string";
    case Kind::seed: return "an integer";
    case Kind::complex_list: return "an array of [re, im] pairs";
  }
  return "a value";
}

}  // namespace

Field real(const std::string& sec, const std::string& key, double* d, Check c) {
  Field f{sec, key, Kind::real};
  f.d = d;
  f.check = c;
  return f;
}

Field integer(const std::string& sec, const std::string& key, int* i, Check c) {
  Field f{sec, key, Kind::integer};
  f.i = i;
  f.check = c;
  return f;
}

std::string node_text(const toml::node& n) {
  if (n.is_table()) return "<table>";
  if (n.is_array()) return "<array>";
  if (auto x = n.as_floating_point()) return io::format_double(x->get());
  if (auto x = n.as_integer()) return std::to_string(x->get());
  if (auto x = n.as_boolean()) return x->get() ? "true" : "false";
  if (auto x = n.as_string()) {
    std::string t = "\"" + x->get() + "\"";
    for (char& ch : t)
      if (ch == '\n' || ch == '\r') ch = ' ';
    return t;
  }
  return "<date/time>";
}

void KeyLoader::fail(int line, const std::string& key, const std::string& value, const std::string& why) const {
  std::string msg = src_ + ":" + (line > 0 ? std::to_string(line) + ":" : std::string()) + " key '" + key + "'";
  if (!value.empty()) msg += " = " + value;
  msg += ": " + why;
  throw ScenarioError(msg, src_, line, key);
}

toml::table KeyLoader::parse(std::string_view text) const {
  reject_unsafe_bytes(text, src_);
  try {
    return toml::parse(text, src_);
  } catch (const toml::parse_error& e) {
    const int line = static_cast<int>(e.source().begin.line);
    std::string desc(e.description());
    for (char& ch : desc)
      if (ch == '\n') ch = ' ';
    throw ScenarioError(src_ + ":" + std::to_string(line) + ": TOML parse error: " + desc, src_, line, "");
  }
}

void KeyLoader::load(const toml::table& root, const std::vector<Field>& fields,
                     const std::function<bool(const std::string&, const toml::node&)>& special) {
  std::map<std::string, const Field*> by_key;
  std::map<std::string, bool> sections;
  for (const Field& f : fields) {
    by_key[f.dotted()] = &f;
    sections[f.section] = true;
  }
  for (auto&& [sec_key, sec_node] : root) {
    const std::string sec(sec_key.str());
    const int sec_line = static_cast<int>(sec_node.source().begin.line);
    if (special && special(sec, sec_node)) continue;
    if (!sections.count(sec)) fail(sec_line, sec, node_text(sec_node), "unknown section or key");
    const toml::table* tbl = sec_node.as_table();
    if (!tbl) fail(sec_line, sec, node_text(sec_node), "must be a table [" + sec + "]");
    for (auto&& [k, node] : *tbl) {
      const std::string dotted = sec + "." + std::string(k.str());
      const int line = static_cast<int>(node.source().begin.line);
      auto it = by_key.find(dotted);
      if (it == by_key.end()) fail(line, dotted, node_text(node), "unknown key");
      set(*it->second, node, dotted, line);
      lines_[dotted] = line;
      texts_[dotted] = node_text(node);
    }
  }
}

void KeyLoader::set(const Field& f, const toml::node& node, const std::string& key, int line) const {
  const std::string text = node_text(node);
  const std::string wrong = std::string("must be ") + type_name(f.kind);
  switch (f.kind) {
    case Kind::real: {
      double x;
      if (auto fp = node.as_floating_point()) x = fp->get();
      else if (auto in = node.as_integer()) x = static_cast<double>(in->get());
      else fail(line, key, text, wrong);
      check(f, x, key, text, line);
      *f.d = x;
      break;
    }
    case Kind::integer: {
      auto in = node.as_integer();
      if (!in) fail(line, key, text, wrong);
      const std::int64_t x = in->get();
      if (x < -1000000 || x > 1000000) fail(line, key, text, "out of range");
      check(f, static_cast<double>(x), key, text, line);
      *f.i = static_cast<int>(x);
      break;
    }
    case Kind::seed: {
      auto in = node.as_integer();
      if (!in) fail(line, key, text, wrong);
      if (in->get() < 0) fail(line, key, text, "must be >= 0");
      *f.u = static_cast<std::uint64_t>(in->get());
      break;
    }
    case Kind::boolean: {
      auto b = node.as_boolean();
      if (!b) fail(line, key, text, wrong);
      *f.b = b->get();
      break;
    }
    case Kind::text: {
      auto t = node.as_string();
      if (!t) fail(line, key, text, wrong);
      *f.str = t->get();
      break;
    }
    case Kind::complex_list: {
      const toml::array* arr = node.as_array();
      if (!arr) fail(line, key, text, wrong);
      std::vector<std::complex<double>> z;
      for (std::size_t k = 0; k < arr->size(); ++k) {
        const toml::array* pair = (*arr)[k].as_array();
        double re = 0, im = 0;
        auto number = [](const toml::node* n, double& x) {
          if (!n) return false;
          if (auto fp = n->as_floating_point()) x = fp->get();
          else if (auto in = n->as_integer()) x = static_cast<double>(in->get());
          else return false;
          return true;
        };
        const std::string item = key + "[" + std::to_string(k + 1) + "]";
        const int at = static_cast<int>((*arr)[k].source().begin.line);  // the element's line
        if (!pair || pair->size() != 2 || !number(pair->get(0), re) || !number(pair->get(1), im))
          fail(at, item, node_text((*arr)[k]), "must be a pair of numbers [re, im]");
        if (!std::isfinite(re) || !std::isfinite(im))
          fail(at, item, "[" + io::format_double(re) + ", " + io::format_double(im) + "]", "must be finite");
        z.emplace_back(re, im);
      }
      *f.z = std::move(z);
      break;
    }
    case Kind::choice: {
      auto t = node.as_string();
      std::string list;
      for (const auto& c : f.choices) list += (list.empty() ? "" : ", ") + ("\"" + c + "\"");
      if (!t) fail(line, key, text, "must be one of " + list);
      for (std::size_t i = 0; i < f.choices.size(); ++i)
        if (f.choices[i] == t->get()) {
          f.set_choice(static_cast<int>(i));
          return;
        }
      fail(line, key, text, "must be one of " + list);
    }
  }
}

void KeyLoader::check(const Field& f, double x, const std::string& key, const std::string& text, int line) const {
  if (!std::isfinite(x)) fail(line, key, text, "must be finite");
  if (f.check == Check::positive && !(x > 0)) fail(line, key, text, "must be > 0");
  if (f.check == Check::non_negative && !(x >= 0)) fail(line, key, text, "must be >= 0");
}

}  // namespace rkse::sim::toml_keys
