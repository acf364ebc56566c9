#include "study/variant_sweep.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>

#include "core/error.hpp"
#include "io/key_suggestion.hpp"
#include "io/value_text.hpp"
#include "io/yaml_writer.hpp"

namespace needlesteer::study {
namespace {

// A product of axes beyond this is a typo, not a study (the shipped sweeps have 33 and 45).
constexpr std::size_t kMaxVariants = 10000;

struct AxisValue {
  std::string label;  // what `{axis}` in the name pattern becomes
  YAML::Node value;   // a scalar (for `set`) or a mapping of variant keys
};

struct Axis {
  std::string name;
  std::vector<AxisValue> values;
  bool all_scalar = true;
};

enum class Op { kValue, kTimes, kOver };

struct SetEntry {
  std::string path;  // "tissue.material.young_modulus"
  std::vector<std::string> parts;
  YAML::Node expr;
  Op op = Op::kValue;
  std::size_t axis = 0;
};

bool is_identifier(const std::string& s) {
  if (s.empty()) return false;
  for (const char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

// A list value's label: its text, with the characters a variant name cannot hold ('.', ' ') as '_'.
std::string label_of(std::string text) {
  for (char& c : text)
    if (c == '.' || c == ' ') c = '_';
  return text;
}

std::optional<double> plain_number(const std::string& s) {
  double x = 0.0;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, x);
  if (ec != std::errc() || ptr != last || first == last || !std::isfinite(x)) return std::nullopt;
  return x;
}

// {a: {b: leaf}} for parts a, b. Built top down: assigning to a yaml-cpp handle rebinds the
// node it shares, so a handle on the axis value (`leaf`) must never be assigned to.
YAML::Node tree_at(const std::vector<std::string>& parts, const YAML::Node& leaf, std::size_t i = 0) {
  if (i == parts.size()) return leaf;
  YAML::Node m(YAML::NodeType::Map);
  m[parts[i]] = tree_at(parts, leaf, i + 1);
  return m;
}

class SweepParser {
 public:
  SweepParser(const YAML::Node& sweep, const YamlSource& src, const std::string& path)
      : sweep_(sweep), src_(src), path_(path) {}

  [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& what) const {
    throw InputError(yaml_where(n, src_), path_ + key + ": " + what);
  }

  void check_keys() const {
    if (!sweep_.IsMap())
      throw InputError(yaml_where(sweep_, src_), path_.substr(0, path_.size() - 1) +
                                                     ": expected a mapping with name, over, and optionally "
                                                     "variant and set");
    const std::vector<std::string> known{"name", "over", "variant", "set"};
    for (auto it = sweep_.begin(); it != sweep_.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : "";
      if (std::find(known.begin(), known.end(), key) == known.end())
        fail(it->first, key, "unknown key" + did_you_mean(key, known) + " (a sweep has: " + join(known) + ")");
    }
    for (const char* required : {"name", "over"})
      if (!sweep_[required].IsDefined())
        throw InputError(yaml_where(sweep_, src_), path_ + required +
                                                       ": missing; a sweep needs name (the variant "
                                                       "name pattern) and over (its axes)");
  }

  std::vector<Axis> axes() const {
    const YAML::Node over = sweep_["over"];
    if (!over.IsMap() || over.size() == 0)
      fail(over, "over",
           "expected a mapping of axes, each a list of values or a mapping label: value "
           "(e.g. over: {r: [0.5, 2]})");
    std::vector<Axis> out;
    for (auto it = over.begin(); it != over.end(); ++it) {
      Axis a;
      a.name = it->first.IsScalar() ? it->first.Scalar() : "";
      const std::string key = "over." + a.name;
      if (!is_identifier(a.name) || a.name == "base")
        fail(it->first, "over",
             "'" + a.name +
                 "' is not an axis name; expected letters, digits and '_' "
                 "(not 'base', which set uses for the base value)");
      for (const Axis& b : out)
        if (b.name == a.name) fail(it->first, key, "duplicate axis");
      const YAML::Node values = it->second;
      if (values.IsSequence() && values.size() > 0) {
        for (std::size_t i = 0; i < values.size(); ++i) {
          if (!values[i].IsScalar())
            fail(values[i], key + "[" + std::to_string(i) + "]",
                 "a list's values must be numbers or strings; give variant keys as a mapping label: {keys}");
          a.values.push_back({label_of(values[i].Scalar()), values[i]});
        }
      } else if (values.IsMap() && values.size() > 0) {
        for (auto v = values.begin(); v != values.end(); ++v) {
          const std::string label = v->first.IsScalar() ? v->first.Scalar() : "";
          if (label.empty()) fail(v->first, key, "a value's label must be a plain name");
          if (!v->second.IsScalar() && !v->second.IsMap())
            fail(v->second, key + "." + label, "expected a number, a string or a mapping of variant keys");
          a.all_scalar = a.all_scalar && v->second.IsScalar();
          a.values.push_back({label, v->second});
        }
      } else {
        fail(values, key, "expected a non-empty list of values or a mapping label: value");
      }
      for (std::size_t i = 0; i < a.values.size(); ++i)
        for (std::size_t k = 0; k < i; ++k)
          if (a.values[i].label == a.values[k].label)
            fail(a.values[i].value, key, "two values have the label '" + a.values[i].label + "'");
      out.push_back(std::move(a));
    }
    return out;
  }

  // The name pattern as literal text and axis indices, checked against the axes.
  std::vector<std::pair<std::string, int>> pattern(const std::vector<Axis>& axes) const {
    const YAML::Node n = sweep_["name"];
    if (!n.IsScalar() || n.Scalar().empty())
      fail(n, "name", "expected a name pattern such as \"iso-E{r}\" ({axis} is the axis value's label)");
    const std::string& s = n.Scalar();
    std::vector<std::pair<std::string, int>> out;  // (literal, -1) or ("", axis)
    std::vector<bool> used(axes.size(), false);
    for (std::size_t i = 0; i < s.size();) {
      const std::size_t open = s.find('{', i);
      if (s.find('}', i) < open) fail(n, "name", "'}' without '{' in '" + s + "'");
      if (open == std::string::npos) {
        out.push_back({s.substr(i), -1});
        break;
      }
      if (open > i) out.push_back({s.substr(i, open - i), -1});
      const std::size_t close = s.find('}', open);
      if (close == std::string::npos) fail(n, "name", "'{' without '}' in '" + s + "'");
      const std::string axis = s.substr(open + 1, close - open - 1);
      int found = -1;
      std::vector<std::string> names;
      for (std::size_t k = 0; k < axes.size(); ++k) {
        names.push_back(axes[k].name);
        if (axes[k].name == axis) found = static_cast<int>(k);
      }
      if (found < 0)
        fail(n, "name", "{" + axis + "} names no axis" + did_you_mean(axis, names) + " (axes: " + join(names) + ")");
      used[static_cast<std::size_t>(found)] = true;
      out.push_back({"", found});
      i = close + 1;
    }
    for (std::size_t k = 0; k < axes.size(); ++k)
      if (!used[k] && axes[k].values.size() > 1)
        fail(n, "name",
             "the pattern '" + s + "' lacks {" + axes[k].name + "}: the variants along axis '" + axes[k].name +
                 "' would share one name");
    return out;
  }

  std::vector<SetEntry> sets(const std::vector<Axis>& axes, const FlatValues& keys) const {
    std::vector<SetEntry> out;
    const YAML::Node set = sweep_["set"];
    if (!set.IsDefined() || set.IsNull()) return out;
    if (!set.IsMap())
      fail(set, "set", "expected a mapping key.path: expression (r, base * r or base / r for an axis r)");
    std::vector<std::string> names, known;
    for (const Axis& a : axes) names.push_back(a.name);
    for (const auto& [k, v] : keys) known.push_back(k);
    for (auto it = set.begin(); it != set.end(); ++it) {
      SetEntry e;
      e.path = it->first.IsScalar() ? it->first.Scalar() : "";
      e.expr = it->second;
      const std::string key = "set." + e.path;
      if (!keys.count(e.path))
        fail(it->first, key,
             "not a key of a variant" + did_you_mean(e.path, known) +
                 " (a key path below the variant, e.g. tissue.material.young_modulus)");
      for (const SetEntry& o : out)
        if (o.path == e.path) fail(it->first, key, "set twice");
      for (std::size_t start = 0;;) {
        const std::size_t dot = e.path.find('.', start);
        e.parts.push_back(e.path.substr(start, dot == std::string::npos ? dot : dot - start));
        if (dot == std::string::npos) break;
        start = dot + 1;
      }
      std::string s;
      if (e.expr.IsScalar())
        for (const char c : e.expr.Scalar())
          if (c != ' ' && c != '\t') s += c;
      std::string axis = s;
      if (s.starts_with("base*")) {
        e.op = Op::kTimes, axis = s.substr(5);
      } else if (s.ends_with("*base")) {
        e.op = Op::kTimes, axis = s.substr(0, s.size() - 5);
      } else if (s.starts_with("base/")) {
        e.op = Op::kOver, axis = s.substr(5);
      }
      const auto found = std::find(names.begin(), names.end(), axis);
      if (found == names.end())
        fail(e.expr, key,
             "'" + (e.expr.IsScalar() ? e.expr.Scalar() : std::string("?")) + "' is not an expression" +
                 did_you_mean(axis, names) + "; expected an axis (" + join(names) +
                 "), base * axis or base / axis (base: the key's value before the sweep sets it)");
      e.axis = static_cast<std::size_t>(found - names.begin());
      const Axis& a = axes[e.axis];
      if (!a.all_scalar)
        fail(e.expr, key,
             "axis '" + a.name +
                 "' has mappings of variant keys as values; set takes an axis of "
                 "numbers or strings");
      if (e.op != Op::kValue) {
        const auto base = plain_number(keys.at(e.path));
        if (!base) fail(e.expr, key, "base * / base / needs a number key; " + e.path + " is " + keys.at(e.path));
        for (const AxisValue& v : a.values) {
          const auto x = plain_number(v.value.Scalar());
          if (!x)
            fail(v.value, "over." + a.name,
                 "'" + v.value.Scalar() + "' is not a plain number, which " + key + " (" + e.expr.Scalar() + ") needs");
          if (e.op == Op::kOver && *x == 0.0) fail(v.value, "over." + a.name, "0: " + key + " divides by it");
        }
      }
      out.push_back(std::move(e));
    }
    return out;
  }

 private:
  const YAML::Node& sweep_;
  const YamlSource& src_;
  const std::string& path_;
};

}  // namespace

std::vector<SweptVariant> expand_sweep(const YAML::Node& sweep, const YamlSource& source, const TrialConfig& base,
                                       const std::string& path) {
  const SweepParser parser(sweep, source, path);
  parser.check_keys();
  const std::vector<Axis> axes = parser.axes();
  const auto pattern = parser.pattern(axes);
  TrialConfig probe = base;
  FlatValues keys;
  write_yaml([&](ConfigVisitor& v) { probe.visit_fields(v); }, 0, nullptr, &keys);
  const std::vector<SetEntry> sets = parser.sets(axes, keys);
  // A missing key is an invalid node in yaml-cpp (its type cannot be asked): an empty one stands in.
  const YAML::Node variant = sweep["variant"].IsDefined() ? sweep["variant"] : YAML::Node(YAML::NodeType::Null);
  if (!variant.IsNull() && !variant.IsMap())
    parser.fail(variant, "variant", "expected a mapping of the keys every generated variant sets (no name)");

  std::size_t total = 1;
  for (const Axis& a : axes) {
    total *= a.values.size();
    if (total > kMaxVariants)
      parser.fail(sweep["over"], "over", "the axes make more than " + std::to_string(kMaxVariants) + " variants");
  }
  std::vector<SweptVariant> out;
  std::vector<std::size_t> at(axes.size(), 0);  // the point, last axis fastest
  for (std::size_t n = 0; n < total; ++n) {
    SweptVariant sv;
    for (const auto& [text, axis] : pattern)
      sv.name +=
          axis < 0 ? text : axes[static_cast<std::size_t>(axis)].values[at[static_cast<std::size_t>(axis)]].label;
    sv.config = base;
    const VisitBody visit = [&](ConfigVisitor& v) { sv.config.visit_fields(v); };
    // Messages name the generated variant as --set does: variants.<name>.key.path.
    const std::string prefix = "variants." + sv.name + ".";
    if (variant.IsMap()) apply_yaml(variant, source, visit, prefix);
    for (std::size_t k = 0; k < axes.size(); ++k)
      if (const YAML::Node& v = axes[k].values[at[k]].value; v.IsMap()) apply_yaml(v, source, visit, prefix);
    FlatValues before;  // `base` in an expression: the value before the sweep's set
    write_yaml(visit, 0, nullptr, &before);
    for (const SetEntry& e : sets) {
      const YAML::Node& v = axes[e.axis].values[at[e.axis]].value;
      if (e.op == Op::kValue) {
        apply_yaml(tree_at(e.parts, v), source, visit, prefix);
        continue;
      }
      const double b = *plain_number(before.at(e.path));
      const double x = *plain_number(v.Scalar());
      const double y = e.op == Op::kTimes ? b * x : b / x;
      // A computed value has no place of its own in the file: its messages point at the expression.
      const YamlSource computed{yaml_where(e.expr, source), false};
      apply_yaml(tree_at(e.parts, YAML::Node(format_number(y))), computed, visit, prefix);
    }
    out.push_back(std::move(sv));
    for (std::size_t k = axes.size(); k-- > 0;) {
      if (++at[k] < axes[k].values.size()) break;
      at[k] = 0;
    }
  }
  return out;
}

}  // namespace needlesteer::study
