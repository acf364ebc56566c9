#include "learn/training_loader.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "learn/key_filter.hpp"
#include "study/key_suggestion.hpp"
#include "study/overrides.hpp"
#include "study/value_text.hpp"
#include "study/yaml_file.hpp"
#include "study/yaml_writer.hpp"

namespace needlesteer::learn {
namespace {

// Names go into file names and Table I: one safe token, as study names.
bool valid_name(const std::string& s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
           c == '+' || c == '.';
  });
}

std::string node_kind(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    default: return "no value";
  }
}

// The list keys of one section, in visiting order.
class ListKeys final : public ListVisitor {
 public:
  explicit ListKeys(std::string_view section) : section_(section) {}
  std::vector<ListKey> keys;
  void strings(const ListKey& k, std::vector<std::string>&) override { add(k); }
  void integers(const ListKey& k, std::vector<int>&) override { add(k); }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& k : keys) out.emplace_back(k.key);
    return out;
  }

 private:
  void add(const ListKey& k) {
    if (k.section == section_) keys.push_back(k);
  }
  std::string_view section_;
};

// Reads the list keys of one section from its mapping node.
class ListReader final : public ListVisitor {
 public:
  ListReader(std::string_view section, const YAML::Node& node, const YamlSource& src)
      : section_(section), node_(node), src_(src) {}

  void strings(const ListKey& k, std::vector<std::string>& value) override {
    const std::string expected = k.kind == ListKind::kPaths ? "a list of database paths"
                                 : k.kind == ListKind::kStatuses
                                     ? "a list of trial statuses (" + join(trial_status_names()) + ")"
                                     : "a list of variant names";
    const YAML::Node list = find(k, expected);
    if (!list.IsDefined()) return;
    const std::string kp = path(k);
    std::vector<std::string> out;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node item = list[i];
      const std::string ip = kp + "[" + std::to_string(i) + "]";
      if (!item.IsScalar() || item.Scalar().empty())
        fail(item, ip, "got " + node_kind(item) + "; expected a non-empty string");
      const std::string text = item.Scalar();
      if (k.kind == ListKind::kStatuses) {
        const auto& ok = trial_status_names();
        if (std::find(ok.begin(), ok.end(), text) == ok.end())
          fail(
              item, ip,
              "'" + text + "' is not a trial status" + did_you_mean(text, ok) + " (expected one of: " + join(ok) + ")");
      }
      if (std::find(out.begin(), out.end(), text) != out.end()) fail(item, ip, "'" + text + "' is listed twice");
      out.push_back(text);
    }
    value = std::move(out);
  }

  void integers(const ListKey& k, std::vector<int>& value) override {
    const YAML::Node list = find(k, "a list of layer widths [512, 512, 512]");
    if (!list.IsDefined()) return;
    const std::string kp = path(k);
    std::vector<int> out;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node item = list[i];
      const std::string ip = kp + "[" + std::to_string(i) + "]";
      const std::string text = item.IsScalar() ? item.Scalar() : "";
      int x = 0;
      const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
      if (!item.IsScalar() || ec != std::errc() || ptr != text.data() + text.size() || text.empty() || x < 1)
        fail(item, ip, "got " + node_kind(item) + "; expected a layer width, an integer >= 1");
      out.push_back(x);
    }
    value = std::move(out);
  }

 private:
  static std::string path(const ListKey& k) { return std::string(k.section) + "." + std::string(k.key); }
  // The list node, checked to be a list (undefined when the key is absent or of another section).
  YAML::Node find(const ListKey& k, const std::string& expected) const {
    if (k.section != section_) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node list = node_[std::string(k.key)];
    if (!list.IsDefined()) return list;
    if (list.IsNull()) return YAML::Node(YAML::NodeType::Sequence);  // `key:` alone: the empty list
    if (!list.IsSequence()) fail(list, path(k), "got " + node_kind(list) + "; expected " + expected);
    return list;
  }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& key_path, const std::string& what) const {
    throw InputError(yaml_where(n, src_), key_path + ": " + what);
  }

  std::string_view section_;
  const YAML::Node& node_;
  const YamlSource& src_;
};

bool has_lists(TrainingConfig& c, std::string_view section) {
  ListKeys keys(section);
  visit_lists(c, keys);
  return !keys.keys.empty();
}

// The list keys of one section that come after scalar key `after`, as flow YAML lines.
class ListWriter final : public ListVisitor {
 public:
  ListWriter(std::string_view section, std::string_view after, std::string& out)
      : section_(section), after_(after), out_(out) {}
  void strings(const ListKey& k, std::vector<std::string>& value) override {
    std::vector<std::string> items;
    for (const auto& x : value) items.push_back(yaml_string(x));
    line(k, items);
  }
  void integers(const ListKey& k, std::vector<int>& value) override {
    std::vector<std::string> items;
    for (const int x : value) items.push_back(std::to_string(x));
    line(k, items);
  }

 private:
  void line(const ListKey& k, const std::vector<std::string>& items) {
    if (k.section != section_ || k.after != after_) return;
    out_.append("  ").append(k.key).append(": [").append(join(items)).append("]\n");
  }
  std::string_view section_, after_;
  std::string& out_;
};

// 6 significant digits: 0.7 + 0.2 + 0.2 reads 1.1, not 1.0999999999999999.
std::string short_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

// Cross-key checks and defaults once the file and every override are in.
void finish(TrainingSpec& spec, const std::filesystem::path& file, const std::string& split_where) {
  TrainingConfig& c = spec.config;
  const std::string where = spec.source_path;
  if (c.train.name.empty()) c.train.name = file.stem().string();
  if (!valid_name(c.train.name))
    throw InputError(
        where, "train.name: '" + c.train.name + "' is not a valid name; expected letters, digits, '_', '-', '+', '.'");
  if (c.train.scenario.empty()) c.train.scenario = c.train.name;
  if (c.data.databases.empty())
    throw InputError(where,
                     "data.databases: no database given; expected a list of results databases made by "
                     "`needlesteer study` (e.g. databases: [../results/dataset_gel.sqlite])");
  if (c.data.statuses.empty())
    throw InputError(where, "data.statuses: empty; expected the trial statuses whose samples are used (e.g. [done])");
  const SplitConfig& s = c.data.split;
  const double sum = s.train + s.validation + s.test;
  if (std::abs(sum - 1.0) > 1e-9)
    throw InputError(split_where.empty() ? where : split_where,
                     "data.split: train + validation + test = " + short_number(sum) + "; expected 1 (given " +
                         format_number(s.train) + " + " + format_number(s.validation) + " + " + format_number(s.test) +
                         ")");
  if (c.network.kind == "fcn" && c.network.hidden.empty())
    throw InputError(where, "network.hidden: empty; an fcn needs at least one hidden layer (e.g. [512, 512, 512])");
}

}  // namespace

void apply_training_yaml(const YAML::Node& root, const YamlSource& src, TrainingConfig& c) {
  if (root.IsNull()) return;
  if (!root.IsMap())
    throw InputError(yaml_where(root, src),
                     "the training file: got " + node_kind(root) +
                         "; expected a mapping of sections (train, data, network, optimizer, output)");
  // Sections without list keys go through the reader in one pass; those with lists are skipped
  // there (it has no list type) and read below, their scalars by the reader, their lists here.
  std::vector<std::string> with_lists;
  for_each_section(c, [&](std::string_view key, Doc, const SectionBody&) {
    if (has_lists(c, key)) with_lists.emplace_back(key);
  });
  apply_yaml(
      root, src,
      [&](ConfigVisitor& v) {
        for_each_section(c, [&](std::string_view key, Doc doc, const SectionBody& body) {
          if (std::find(with_lists.begin(), with_lists.end(), key) == with_lists.end()) v.section(key, doc, body);
        });
      },
      "", with_lists);
  for_each_section(c, [&](std::string_view key, Doc, const SectionBody& body) {
    const std::string k(key);
    if (std::find(with_lists.begin(), with_lists.end(), k) == with_lists.end()) return;
    const YAML::Node node = root[k];
    if (!node.IsDefined()) return;
    ListKeys lists(key);
    visit_lists(c, lists);
    apply_yaml(node, src, body, k + ".", lists.names());
    if (!node.IsMap()) return;  // null: an empty section
    ListReader reader(key, node, src);
    visit_lists(c, reader);
  });
}

std::string write_training_yaml(TrainingConfig& c) {
  std::string out;
  for_each_section(c, [&](std::string_view key, Doc, const SectionBody& body) {
    out.append(key).append(":\n");
    ListWriter first(key, "", out);
    visit_lists(c, first);
    for (const std::string& scalar : config_keys(body)) {
      out += write_yaml(only_key(body, scalar), 2);
      ListWriter after(key, scalar, out);
      visit_lists(c, after);
    }
  });
  return out;
}

std::filesystem::path TrainingSpec::resolve(const std::string& p) const {
  const std::filesystem::path path(p);
  if (path.is_absolute()) return path.lexically_normal();
  return (base_dir / path).lexically_normal();
}

std::vector<std::filesystem::path> TrainingSpec::database_paths() const {
  std::vector<std::filesystem::path> out;
  for (const auto& d : config.data.databases) out.push_back(resolve(d));
  return out;
}

std::filesystem::path TrainingSpec::output_database() const {
  if (!config.output.database.empty()) return resolve(config.output.database);
  return resolve(config.data.databases.front());
}

std::filesystem::path TrainingSpec::model_path() const {
  if (!config.output.model.empty()) return resolve(config.output.model);
  return resolve(config.data.databases.front()).parent_path() / (config.train.name + ".nsmodel");
}

TrainingSpec load_training(const std::filesystem::path& file, const TrainingOverrides& overrides) {
  TrainingSpec spec;
  spec.source_path = file.string();
  spec.base_dir = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
  spec.yaml_text = read_input_file(file, "training file");
  const YamlSource src{file.string(), true};
  const YAML::Node root = parse_yaml(spec.yaml_text, src.name);
  if (root.IsNull())
    throw InputError(src.name,
                     "the training file is empty; expected a mapping with train, data, network, "
                     "optimizer, output sections (schema/train.md)");
  apply_training_yaml(root, src, spec.config);
  std::string split_where;
  // (A missing key gives an invalid node whose Type() throws: test IsDefined() first.)
  if (const YAML::Node data = root["data"]; data.IsDefined() && data.IsMap() && data["split"].IsDefined())
    split_where = yaml_where(data["split"], src);
  for (const auto& text : overrides.set) {
    const SetItem item = parse_set_item(text);
    if (!item.variant.empty())
      throw InputError(item.source().name,
                       "variants: unknown key; a training file has the sections train, data, "
                       "network, optimizer, output");
    apply_training_yaml(item.tree, item.source(), spec.config);
    if (item.path.rfind("data.split", 0) == 0) split_where = item.source().name;
    spec.overrides.push_back(text);
  }
  if (overrides.threads) {
    if (*overrides.threads < 0)
      throw InputError("--threads", std::to_string(*overrides.threads) + " is out of range; expected >= 0");
    spec.config.train.threads = *overrides.threads;
  }
  finish(spec, file, split_where);
  spec.resolved_yaml = write_training_yaml(spec.config);
  return spec;
}

}  // namespace needlesteer::learn
