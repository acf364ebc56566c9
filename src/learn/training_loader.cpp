#include "learn/training_loader.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "io/file.hpp"
#include "io/value_text.hpp"
#include "io/yaml_file.hpp"
#include "io/yaml_writer.hpp"
#include "study/overrides.hpp"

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
  if (c.network.kind == nn::NetworkKind::kFcn && c.network.hidden.empty())
    throw InputError(where, "network.hidden: empty; an fcn needs at least one hidden layer (e.g. [512, 512, 512])");
}

}  // namespace

void apply_training_yaml(const YAML::Node& root, const YamlSource& src, TrainingConfig& c) {
  if (root.IsNull()) return;
  if (!root.IsMap())
    throw InputError(yaml_where(root, src),
                     "the training file: got " + yaml_kind_name(root) +
                         "; expected a mapping of sections (train, data, network, optimizer, output)");
  apply_yaml(root, src, [&](ConfigVisitor& v) { c.visit_fields(v); });
}

std::string write_training_yaml(TrainingConfig& c) {
  return write_yaml([&](ConfigVisitor& v) { c.visit_fields(v); });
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
