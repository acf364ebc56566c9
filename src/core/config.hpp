#pragma once
// Typed configuration, described once. Every config struct of every layer has a member
//   void visit_fields(ConfigVisitor& v);
// that names each field with its key, unit, bounds, and documentation (meaning + where the
// default comes from). The same description drives the YAML parser (study/), the resolved-study
// printer, `--set` overrides, and the generated study reference in schema/ — so the documented
// keys and the parsed keys cannot drift apart. Lower layers know nothing of YAML.
#include <cstddef>
#include <functional>
#include <initializer_list>
#include <limits>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/pose.hpp"
#include "core/units.hpp"

namespace needlesteer {

/// Allowed range of a number; checked NaN-safe by the parser.
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static Bounds any() { return {}; }
  static Bounds positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Bounds non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Bounds closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Bounds open(double lo, double hi) { return {lo, hi, true, true}; }
  static Bounds at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }

  bool contains(double x) const {
    if (!(x == x)) return false;  // NaN
    const bool above = lo_open ? x > lo : x >= lo;
    const bool below = hi_open ? x < hi : x <= hi;
    return above && below;
  }
};

/// What a key means and where its default comes from ("paper IV.B", "docs/references.md: UR3e", ...).
struct Doc {
  std::string_view text;
  std::string_view source = "";
};

/// What the items of a list key are called, in the reader's messages and in the reference.
struct ListItems {
  std::string_view plural;    // "expected a list of <plural>": "database paths"
  std::string_view singular;  // one item: "'x' is not a <singular>", "expected a <singular>, an integer >= 1"
  std::string_view type;      // the reference's type column: "list of paths"
  std::string_view allowed;   // the reference's allowed column (a list of choices: its options)
};

struct ParameterDraw;  // core/parameter_draw.hpp
/// Key path ("tissue.material.young_modulus") -> the distribution its value is drawn from per trial.
using ParameterDraws = std::map<std::string, ParameterDraw>;

class ConfigVisitor {
 public:
  virtual ~ConfigVisitor() = default;
  /// A physical quantity in SI (YAML: number, or string with a unit of dimension `dim`).
  virtual void quantity(std::string_view key, double& value, Dimension dim, Bounds bounds, Doc doc) = 0;
  /// Three quantities of one dimension (YAML: [x, y, z], each a number or a string with unit).
  virtual void vector3(std::string_view key, Vec3& value, Dimension dim, Doc doc) = 0;
  virtual void integer(std::string_view key, int& value, Bounds bounds, Doc doc) = 0;
  /// 64-bit unsigned (seeds).
  virtual void seed(std::string_view key, unsigned long long& value, Doc doc) = 0;
  virtual void flag(std::string_view key, bool& value, Doc doc) = 0;
  virtual void text(std::string_view key, std::string& value, Doc doc) = 0;
  /// A string that must be one of `options`.
  virtual void choice(std::string_view key, std::string& value, std::initializer_list<std::string_view> options,
                      Doc doc) = 0;
  /// Distinct non-empty strings (YAML: [a, b]; `key:` alone is the empty list); with `options`,
  /// each must be one of them.
  virtual void text_list(std::string_view key, std::vector<std::string>& value, ListItems items,
                         std::span<const std::string> options, Doc doc) = 0;
  /// Integers, each within `bounds` (YAML: [512, 512]; `key:` alone is the empty list).
  virtual void integer_list(std::string_view key, std::vector<int>& value, ListItems items, Bounds bounds, Doc doc) = 0;
  /// A nested mapping; `body` visits its fields.
  virtual void section(std::string_view key, Doc doc, const std::function<void(ConfigVisitor&)>& body) = 0;
  /// The per-trial draws of the keys visited after it at this level and below (a config whose
  /// numbers may be drawn calls it first): the YAML reader fills them, the writer prints them.
  virtual void parameter_draws(ParameterDraws& /*draws*/) {}
};

/// A choice held as an enum, so the step compares enumerators, not strings: `names` spells the
/// enumerators 0, 1, 2, ... in their declaration order (the YAML, the schema and `validate` keep
/// the names).
template <class E>
void enum_choice(ConfigVisitor& v, std::string_view key, E& value, std::initializer_list<std::string_view> names,
                 Doc doc) {
  const auto index = static_cast<std::size_t>(value);
  std::string text(index < names.size() ? names.begin()[index] : std::string_view());
  v.choice(key, text, names, doc);
  std::size_t i = 0;
  for (const std::string_view n : names) {
    if (n == text) {
      value = static_cast<E>(i);
      return;
    }
    ++i;
  }
  // A visitor that hands back a name outside `names` broke choice()'s contract.
  throw std::logic_error("enum_choice: '" + text + "' is not an option of " + std::string(key));
}

/// Convenience: visit a sub-struct that has visit_fields() as a section.
template <class T>
void visit_section(ConfigVisitor& v, std::string_view key, T& sub, Doc doc) {
  v.section(key, doc, [&sub](ConfigVisitor& inner) { sub.visit_fields(inner); });
}

}  // namespace needlesteer
