// The TOML machinery of the project's configuration files (scenario files, stage files): a table
// of typed keys, each bound to a field, loaded from TOML text with one-line messages
//   "<file>:<line>: key '<section.key>' = <value>: <reason>"   (ScenarioError)
// The text is checked for the bytes toml++ 3.3 mishandles before the parser sees it (KeyLoader::
// parse). Included by the loaders only (scenario.cpp, stage.cpp): it brings in toml++.
#pragma once
#include <complex>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <vector>

#include "rkse/design/names.hpp"
#include "rkse/sim/scenario.hpp"

namespace rkse::sim::toml_keys {

enum class Check { finite, positive, non_negative };
enum class Kind { real, integer, boolean, choice, text, seed, complex_list };

struct Field {
  Field(std::string sec, std::string k, Kind kd) : section(std::move(sec)), key(std::move(k)), kind(kd) {}
  std::string section, key;
  Kind kind;
  double* d = nullptr;
  int* i = nullptr;
  bool* b = nullptr;
  std::string* str = nullptr;
  std::uint64_t* u = nullptr;
  std::vector<std::complex<double>>* z = nullptr;  // complex_list: [[re, im], ...]
  Check check = Check::finite;
  std::vector<std::string> choices;
  std::function<void(int)> set_choice;
  std::function<int()> get_choice;
  std::string dotted() const { return section + "." + key; }
};

/// A choice among names in the order of the enumerators of E.
template <class E>
Field choice(const std::string& sec, const std::string& key, E* e, std::vector<std::string> names) {
  Field f{sec, key, Kind::choice};
  f.choices = std::move(names);
  f.set_choice = [e](int k) { *e = static_cast<E>(k); };
  f.get_choice = [e]() { return static_cast<int>(*e); };
  return f;
}
/// A choice among the names of a design/names.hpp table.
template <class E, std::size_t N>
Field choice(const std::string& sec, const std::string& key, E* e, const design::NamedChoice<E> (&table)[N]) {
  Field f{sec, key, Kind::choice};
  f.choices = design::choice_names(table);
  f.set_choice = [e, &table](int k) { *e = table[k].value; };
  f.get_choice = [e, &table]() {
    for (std::size_t k = 0; k < N; ++k)
      if (table[k].value == *e) return static_cast<int>(k);
    return 0;
  };
  return f;
}
Field real(const std::string& sec, const std::string& key, double* d, Check c);
Field integer(const std::string& sec, const std::string& key, int* i, Check c);

/// A value as messages show it: numbers shortest round-trip, strings quoted, "<array>".
std::string node_text(const toml::node& n);

class KeyLoader {
 public:
  explicit KeyLoader(std::string source) : src_(std::move(source)) {}
  const std::string& source() const { return src_; }

  /// Throws ScenarioError "<source>:<line>: key '<key>' = <value>: <why>" (no line for 0, no
  /// value for "").
  [[noreturn]] void fail(int line, const std::string& key, const std::string& value, const std::string& why) const;

  /// Parses TOML after refusing control characters everywhere and non-ASCII text outside
  /// comments, with the line (toml++ 3.3 asserts or reaches __builtin_unreachable on some of
  /// them; tests/fuzz found them). Parse errors become ScenarioError "<source>:<line>: TOML
  /// parse error: ...".
  toml::table parse(std::string_view text) const;

  /// Sets `fields` from root's [section] key = value. A section `special` accepts (returns true
  /// for) is left to it; any other unknown section or key, a wrong type, a non-finite or
  /// out-of-range value fails. Records each key's line and text (line(), text()).
  void load(const toml::table& root, const std::vector<Field>& fields,
            const std::function<bool(const std::string& section, const toml::node& node)>& special = {});

  /// One key's value into its field (with the checks of load()).
  void set(const Field& f, const toml::node& node, const std::string& key, int line) const;

  /// The line a key was given on (0: not given) and its value's text.
  int line(const std::string& key) const {
    auto it = lines_.find(key);
    return it == lines_.end() ? 0 : it->second;
  }
  std::string text(const std::string& key) const {
    auto it = texts_.find(key);
    return it == texts_.end() ? std::string() : it->second;
  }
  void record(const std::string& key, int line) { lines_[key] = line; }

 private:
  void check(const Field& f, double x, const std::string& key, const std::string& text, int line) const;
  std::string src_;
  std::map<std::string, int> lines_;
  std::map<std::string, std::string> texts_;
};

}  // namespace rkse::sim::toml_keys
