#include "io/yaml_reader.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/error.hpp"
#include "core/parameter_draw.hpp"
#include "io/key_suggestion.hpp"
#include "io/value_text.hpp"

namespace needlesteer::io {
namespace {

class KeyLister final : public ConfigVisitor {
 public:
  std::vector<std::string> keys;
  void quantity(std::string_view k, double&, Dimension, Bounds, Doc) override { add(k); }
  void vector3(std::string_view k, Vec3&, Dimension, Doc) override { add(k); }
  void integer(std::string_view k, int&, Bounds, Doc) override { add(k); }
  void seed(std::string_view k, unsigned long long&, Doc) override { add(k); }
  void flag(std::string_view k, bool&, Doc) override { add(k); }
  void text(std::string_view k, std::string&, Doc) override { add(k); }
  void choice(std::string_view k, std::string&, std::initializer_list<std::string_view>, Doc) override { add(k); }
  void text_list(std::string_view k, std::vector<std::string>&, ListItems, std::span<const std::string>, Doc) override {
    add(k);
  }
  void integer_list(std::string_view k, std::vector<int>&, ListItems, Bounds, Doc) override { add(k); }
  void section(std::string_view k, Doc, const std::function<void(ConfigVisitor&)>&) override { add(k); }

 private:
  void add(std::string_view k) { keys.emplace_back(k); }
};

}  // namespace

std::string yaml_kind_name(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Null: return "no value";
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    default: return "nothing";
  }
}

namespace {

// "what; did you mean 'x'? (expected one of: ...)" or "what; expected one of: ...".
std::string with_options(const std::string& what, const std::string& word, const std::vector<std::string>& options) {
  const auto m = closest_match(word, options);
  if (m) return what + "; did you mean '" + *m + "'? (expected one of: " + join(options) + ")";
  return what + "; expected one of: " + join(options);
}

std::string quantity_expected(Dimension dim) {
  if (dim == Dimension::kDimensionless) return "a plain number";
  return "a " + std::string(dimension_name(dim)) + ": a number in " + std::string(si_unit(dim)) +
         " or a string with a unit";
}

struct Entry {
  std::string key;
  YAML::Node key_node;
  YAML::Node value;
};

void apply_to(const YAML::Node& node, const YamlSource& source, const VisitBody& body, const std::string& path,
              const std::vector<std::string>& skipped, ParameterDraws* draws, const std::string& config_path);

class Reader final : public ConfigVisitor {
 public:
  Reader(const YamlSource& source, std::string path, std::vector<Entry> entries, ParameterDraws* draws,
         std::string config_path)
      : source_(source),
        path_(std::move(path)),
        entries_(std::move(entries)),
        draws_(draws),
        config_path_(std::move(config_path)) {}

  void parameter_draws(ParameterDraws& draws) override { draws_ = &draws; }

  void quantity(std::string_view key, double& value, Dimension dim, Bounds bounds, Doc) override {
    const Entry* e = find(key);
    if (!e) return;
    if (read_draw(*e, 1, false, dim, bounds)) return;
    value = read_quantity(e->value, dim, bounds, path_ + e->key);
  }

  void vector3(std::string_view key, Vec3& value, Dimension dim, Doc) override {
    const Entry* e = find(key);
    if (!e) return;
    if (read_draw(*e, 3, false, dim, Bounds::any())) return;
    value = read_vector3(e->value, dim, path_ + e->key);
  }

  void integer(std::string_view key, int& value, Bounds bounds, Doc) override {
    const Entry* e = find(key);
    if (!e) return;
    if (read_draw(*e, 1, true, Dimension::kDimensionless, bounds)) return;
    value = read_integer(e->value, bounds, path_ + e->key);
  }

  void seed(std::string_view key, unsigned long long& value, Doc) override {
    const Entry* e = find(key);
    if (!e) return;
    const std::string kp = path_ + e->key;
    const std::string s = scalar(e->value, kp, "an unsigned 64-bit integer");
    unsigned long long x = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
    if (ec != std::errc() || ptr != s.data() + s.size() || s.empty())
      fail(e->value, kp, "'" + s + "' is not a seed; expected an integer in [0, 2^64)");
    value = x;
  }

  void flag(std::string_view key, bool& value, Doc) override {
    const Entry* e = find(key);
    if (!e) return;
    const std::string kp = path_ + e->key;
    const std::string s = scalar(e->value, kp, "true or false");
    if (s == "true" || s == "True" || s == "TRUE") {
      value = true;
    } else if (s == "false" || s == "False" || s == "FALSE") {
      value = false;
    } else {
      fail(e->value, kp, "'" + s + "' is not a flag; expected true or false");
    }
  }

  void text(std::string_view key, std::string& value, Doc) override {
    const Entry* e = find(key);
    if (!e) return;
    if (e->value.IsNull()) {  // `key:` with nothing after it: the empty string
      value.clear();
      return;
    }
    value = scalar(e->value, path_ + e->key, "a string");
  }

  void choice(std::string_view key, std::string& value, std::initializer_list<std::string_view> options, Doc) override {
    const Entry* e = find(key);
    if (!e) return;
    const std::string kp = path_ + e->key;
    std::vector<std::string> opts(options.begin(), options.end());
    const std::string s = scalar(e->value, kp, "one of: " + join(opts));
    for (const auto& o : opts)
      if (o == s) {
        value = s;
        return;
      }
    fail(e->value, kp, with_options("'" + s + "' is not a valid choice", s, opts));
  }

  void text_list(std::string_view key, std::vector<std::string>& value, ListItems items,
                 std::span<const std::string> options, Doc) override {
    std::vector<std::string> opts(options.begin(), options.end());
    const std::string expected =
        "a list of " + std::string(items.plural) + (opts.empty() ? "" : " (" + join(opts) + ")");
    const YAML::Node* list = sequence(key, expected);
    if (!list) return;
    const std::string kp = path_ + std::string(key);
    std::vector<std::string> out;
    for (std::size_t i = 0; i < list->size(); ++i) {
      const YAML::Node item = (*list)[i];
      const std::string ip = kp + "[" + std::to_string(i) + "]";
      if (!item.IsScalar() || item.Scalar().empty())
        fail(item, ip, "got " + yaml_kind_name(item) + "; expected a non-empty string");
      const std::string s = item.Scalar();
      if (!opts.empty() && std::find(opts.begin(), opts.end(), s) == opts.end())
        fail(item, ip,
             "'" + s + "' is not a " + std::string(items.singular) + did_you_mean(s, opts) +
                 " (expected one of: " + join(opts) + ")");
      if (std::find(out.begin(), out.end(), s) != out.end()) fail(item, ip, "'" + s + "' is listed twice");
      out.push_back(s);
    }
    value = std::move(out);
  }

  void integer_list(std::string_view key, std::vector<int>& value, ListItems items, Bounds bounds, Doc) override {
    const std::string each = "an integer " + format_bounds(bounds);
    const YAML::Node* list = sequence(key, "a list of " + std::string(items.plural) + ", each " + each);
    if (!list) return;
    const std::string kp = path_ + std::string(key);
    std::vector<int> out;
    for (std::size_t i = 0; i < list->size(); ++i) {
      const YAML::Node item = (*list)[i];
      const std::string s = item.IsScalar() ? item.Scalar() : "";
      int x = 0;
      const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
      if (!item.IsScalar() || ec != std::errc() || ptr != s.data() + s.size() || s.empty() ||
          !bounds.contains(static_cast<double>(x)))
        fail(item, kp + "[" + std::to_string(i) + "]",
             "got " + yaml_kind_name(item) + "; expected a " + std::string(items.singular) + ", " + each);
      out.push_back(x);
    }
    value = std::move(out);
  }

  void section(std::string_view key, Doc, const std::function<void(ConfigVisitor&)>& body) override {
    const Entry* e = find(key);
    if (!e) return;
    apply_to(e->value, source_, body, path_ + e->key + ".", {}, draws_, config_path_ + e->key + ".");
  }

 private:
  const Entry* find(std::string_view key) const {
    for (const auto& e : entries_)
      if (e.key == key) return &e;
    return nullptr;
  }

  // The list given for `key` (`key:` alone: the empty list), or nullptr when the key is absent.
  const YAML::Node* sequence(std::string_view key, const std::string& expected) {
    const Entry* e = find(key);
    if (!e) return nullptr;
    if (e->value.IsNull()) return &empty_list_;
    if (!e->value.IsSequence())
      fail(e->value, path_ + e->key, "got " + yaml_kind_name(e->value) + "; expected " + expected);
    return &e->value;
  }

  [[noreturn]] void fail(const YAML::Node& n, const std::string& key_path, const std::string& what) const {
    throw InputError(yaml_where(n, source_), key_path + ": " + what);
  }

  std::string scalar(const YAML::Node& n, const std::string& kp, const std::string& expected) const {
    if (!n.IsScalar()) fail(n, kp, "got " + yaml_kind_name(n) + "; expected " + expected);
    return n.Scalar();
  }

  int read_integer(const YAML::Node& n, const Bounds& bounds, const std::string& kp) const {
    const std::string s = scalar(n, kp, "an integer");
    long long x = 0;
    const char* first = s.data();
    const char* last = s.data() + s.size();
    if (first != last && *first == '+') ++first;
    const auto [ptr, ec] = std::from_chars(first, last, x);
    if (ec != std::errc() || ptr != last || first == last)
      fail(n, kp, "'" + s + "' is not an integer; expected an integer " + format_bounds(bounds));
    if (!bounds.contains(static_cast<double>(x)) || x < std::numeric_limits<int>::min() ||
        x > std::numeric_limits<int>::max())
      fail(n, kp, s + " is out of range; expected " + format_bounds(bounds));
    return static_cast<int>(x);
  }

  Vec3 read_vector3(const YAML::Node& n, Dimension dim, const std::string& kp) const {
    if (!n.IsSequence() || n.size() != 3)
      fail(n, kp,
           "got " + yaml_kind_name(n) + "; expected a list of 3 values [x, y, z], each " + quantity_expected(dim));
    Vec3 v;
    for (std::size_t i = 0; i < 3; ++i)
      v[static_cast<Eigen::Index>(i)] = read_quantity(n[i], dim, Bounds::any(), kp + "[" + std::to_string(i) + "]");
    return v;
  }

  // A drawn value (`{uniform: [a, b]}`, `{log_uniform: [a, b]}`, `{choice: [a, b, ...]}`, and for
  // vectors `{unit_vector: any}`): recorded in the draws, true. A plain value: the key's earlier
  // draw (a base study's) is dropped, false.
  bool read_draw(const Entry& e, int width, bool integer, Dimension dim, const Bounds& bounds) {
    const std::string kp = path_ + e.key;
    const std::string config_key = config_path_ + e.key;
    if (!e.value.IsMap()) {
      if (draws_) draws_->erase(config_key);
      return false;
    }
    std::vector<std::string> kinds = {"uniform", "choice"};
    if (!integer) kinds.insert(kinds.begin() + 1, "log_uniform");
    if (width == 3) kinds.push_back("unit_vector");
    const std::string forms = width == 3 ? "{uniform: [[x, y, z], [x, y, z]]}, {choice: [[x, y, z], ...]} or "
                                           "{unit_vector: any}"
                                         : (integer ? "{uniform: [a, b]} or {choice: [a, b, ...]}"
                                                    : "{uniform: [a, b]}, {log_uniform: [a, b]} or {choice: [a, ...]}");
    if (!draws_)
      fail(e.value, kp,
           "got a mapping; a value drawn per trial (" + forms +
               ") is allowed in a trial's keys only, and this key is not one");
    if (e.value.size() != 1)
      fail(e.value, kp,
           "got a mapping of " + std::to_string(e.value.size()) + " keys; a drawn value is one of " + forms);
    const std::string kind = e.value.begin()->first.Scalar();
    if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) {
      if (closest_match(kind, kinds))  // a misspelt distribution
        fail(e.value.begin()->first, kp, with_options("'" + kind + "' is not a distribution", kind, kinds));
      fail(e.value, kp,
           "got a mapping; expected " +
               (integer      ? "an integer " + format_bounds(bounds)
                : width == 3 ? "a list of 3 values [x, y, z], each " + quantity_expected(dim)
                             : quantity_expected(dim)) +
               ", or a value drawn per trial: " + forms);
    }
    const YAML::Node arg = e.value.begin()->second;
    const std::string ap = kp + "." + kind;
    ParameterDraw d;
    d.width = width;
    d.integer = integer;
    d.where = yaml_where(e.value, source_);
    const auto one = [&](const YAML::Node& n, const std::string& at) {
      if (width == 3) {
        const Vec3 v = read_vector3(n, dim, at);
        d.values.insert(d.values.end(), v.data(), v.data() + 3);
      } else {
        d.values.push_back(integer ? read_integer(n, bounds, at) : read_quantity(n, dim, bounds, at));
      }
    };
    if (kind == "uniform" || kind == "log_uniform") {
      d.kind = kind == "uniform" ? DrawKind::kUniform : DrawKind::kLogUniform;
      if (!arg.IsSequence() || arg.size() != 2) fail(arg, ap, "got " + yaml_kind_name(arg) + "; expected [low, high]");
      one(arg[0], ap + "[0]");
      one(arg[1], ap + "[1]");
      for (int k = 0; k < width; ++k) {
        const double lo = d.values[static_cast<std::size_t>(k)], hi = d.values[static_cast<std::size_t>(width + k)];
        if (!(lo < hi) && !(width == 3 && lo == hi))
          fail(arg, ap,
               "the low end must be below the high end (got " + format_number(lo) + " and " + format_number(hi) + ")");
        if (d.kind == DrawKind::kLogUniform && !(lo > 0.0))
          fail(arg, ap, "log_uniform needs a low end > 0 (got " + format_number(lo) + ")");
      }
    } else if (kind == "choice") {
      d.kind = DrawKind::kChoice;
      if (!arg.IsSequence() || arg.size() == 0)
        fail(arg, ap, "got " + yaml_kind_name(arg) + "; expected a non-empty list of values");
      for (std::size_t i = 0; i < arg.size(); ++i) one(arg[i], ap + "[" + std::to_string(i) + "]");
    } else {
      d.kind = DrawKind::kUnitVector;
      if (!arg.IsScalar() || arg.Scalar() != "any")
        fail(arg, ap, "got " + yaml_kind_name(arg) + "; expected any (a direction uniform on the sphere)");
    }
    (*draws_)[config_key] = std::move(d);
    return true;
  }

  double read_quantity(const YAML::Node& n, Dimension dim, const Bounds& bounds, const std::string& kp) const {
    const std::string s = scalar(n, kp, quantity_expected(dim));
    double x = 0.0;
    try {
      x = parse_quantity(s, dim);
    } catch (const std::invalid_argument& err) {
      fail(n, kp, err.what());
    }
    if (!bounds.contains(x)) {
      const std::string unit(si_unit(dim));
      fail(n, kp,
           format_number(x) + (unit.empty() ? "" : " " + unit) + " is out of range; expected " +
               format_bounds(bounds, unit));
    }
    return x;
  }

  const YamlSource& source_;
  std::string path_;
  std::vector<Entry> entries_;
  ParameterDraws* draws_;    // bound by parameter_draws(); null: no key here may be drawn
  std::string config_path_;  // the key path relative to the config whose draws these are
  YAML::Node empty_list_{YAML::NodeType::Sequence};
};

}  // namespace

std::string yaml_where(const YAML::Node& node, const YamlSource& source) {
  const YAML::Mark m = node.Mark();
  if (!source.has_positions || m.line < 0) return source.name;
  return source.name + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

std::vector<std::string> config_keys(const VisitBody& body) {
  KeyLister lister;
  body(lister);
  return lister.keys;
}

namespace {

void apply_to(const YAML::Node& node, const YamlSource& source, const VisitBody& body, const std::string& path,
              const std::vector<std::string>& skipped, ParameterDraws* draws, const std::string& config_path) {
  const std::string where_path = path.empty() ? "the study" : path.substr(0, path.size() - 1);
  if (node.IsNull()) return;
  if (!node.IsMap())
    throw InputError(yaml_where(node, source), where_path + ": got " + yaml_kind_name(node) +
                                                   "; expected a mapping of keys (" + join(config_keys(body)) + ")");
  const std::vector<std::string> known = config_keys(body);
  std::vector<std::string> accepted = known;
  accepted.insert(accepted.end(), skipped.begin(), skipped.end());
  std::vector<Entry> entries;
  std::vector<Entry> seen;  // every key given, for the duplicate check
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Node k = it->first;
    if (!k.IsScalar())
      throw InputError(yaml_where(k, source), where_path + ": a key must be a plain name, got " + yaml_kind_name(k));
    const std::string key = k.Scalar();
    bool ok = false;
    for (const auto& a : accepted) ok = ok || a == key;
    if (!ok) throw InputError(yaml_where(k, source), path + key + ": " + with_options("unknown key", key, accepted));
    for (const auto& e : seen)
      if (e.key == key)
        throw InputError(yaml_where(k, source),
                         path + key + ": duplicate key (first given at " + yaml_where(e.key_node, source) + ")");
    seen.push_back({key, k, {}});
    bool skip = false;
    for (const auto& s : skipped) skip = skip || s == key;
    if (!skip) entries.push_back({key, k, it->second});
  }
  Reader reader(source, path, std::move(entries), draws, config_path);
  body(reader);
}

}  // namespace

void apply_yaml(const YAML::Node& node, const YamlSource& source, const VisitBody& body, const std::string& path,
                const std::vector<std::string>& skipped) {
  apply_to(node, source, body, path, skipped, nullptr, "");
}

}  // namespace needlesteer::io
