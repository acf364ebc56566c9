// load_study: file -> YAML tree -> base TrialConfig (+ --set) -> variants (+ variant --set)
// -> cross-field checks -> resolved YAML and content hash.
#include "control/guarded_controller.hpp"
#include "core/error.hpp"
#include "core/layers.hpp"
#include "core/rng.hpp"
#include "io/hash.hpp"
#include "io/key_suggestion.hpp"
#include "io/yaml_file.hpp"
#include "io/yaml_reader.hpp"
#include "io/yaml_writer.hpp"
#include "nn/model_file.hpp"
#include "study/cross_checks.hpp"
#include "study/overrides.hpp"
#include "study/study.hpp"
#include "study/study_chain.hpp"
#include "study/study_document.hpp"
#include "study/variant_sweep.hpp"

namespace needlesteer::study {
namespace {

// Names appear in `--set variants.<name>.k=v` and in file names: keep them to one safe token.
bool valid_name(const std::string& s, bool allow_dot) {
  if (s.empty()) return false;
  for (const char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '+' || (allow_dot && c == '.');
    if (!ok) return false;
  }
  return true;
}

struct ParsedVariant {
  std::string name;
  TrialConfig config;
  std::string where;  // for cross-field messages
};

std::vector<ParsedVariant> read_variants(const YAML::Node& list, const YamlSource& src, const TrialConfig& base) {
  std::vector<ParsedVariant> out;
  if (!list.IsDefined() || list.IsNull()) {
    out.push_back({base.controller.kind, base, src.name});
    return out;
  }
  if (!list.IsSequence() || list.size() == 0)
    throw InputError(yaml_where(list, src),
                     "variants: expected a non-empty list of mappings, each with a name "
                     "and the keys it overrides (e.g. - {name: iso, controller: {kind: "
                     "iso-constraint}}), or a sweep");
  const auto add = [&](ParsedVariant v, const YAML::Node& item, const std::string& path) {
    if (!valid_name(v.name, false))
      throw InputError(
          yaml_where(item, src),
          path + "name: '" + v.name + "' is not a valid variant name; expected letters, digits, '_', '-', '+'");
    for (const auto& other : out)
      if (other.name == v.name)
        throw InputError(yaml_where(item, src), path + "name: duplicate variant name '" + v.name + "' (also at " +
                                                    other.where + "); give each variant its own name");
    out.push_back(std::move(v));
  };
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node item = list[i];
    const std::string path = "variants[" + std::to_string(i) + "].";
    if (!item.IsMap())
      throw InputError(yaml_where(item, src),
                       path.substr(0, path.size() - 1) + ": expected a mapping with a name and the keys it overrides");
    if (item["sweep"].IsDefined()) {
      if (item.size() != 1)
        throw InputError(yaml_where(item, src), path +
                                                    "sweep: a sweep entry has no other keys (put the keys "
                                                    "its variants share under sweep.variant)");
      const YAML::Node sweep = item["sweep"];
      for (auto& sv : expand_sweep(sweep, src, base, path + "sweep."))
        add({sv.name, std::move(sv.config), yaml_where(sweep, src) + " (sweep)"}, sweep, path + "sweep.");
      continue;
    }
    ParsedVariant v{"", base, yaml_where(item, src)};
    apply_yaml(
        item, src, [&](ConfigVisitor& vis) { visit_variant(vis, v.name, v.config); }, path);
    if (v.name.empty()) v.name = v.config.controller.kind;
    add(std::move(v), item, path);
  }
  return out;
}

// A study from its chain of files (the root-most base first; one layer for a text study).
// `file` is the study as given: its path names it in messages, its stem is the default
// study.name, and its folder resolves model paths.
Study resolve_study(const std::vector<StudyLayer>& chain, const std::filesystem::path& file,
                    const StudyOverrides& overrides) {
  Study study;
  study.source_path = file.string();
  // The file's bases first: each applies its keys over the one before (maps merge key by key,
  // lists and scalars replace), read with its own source so messages name the file at fault.
  study.yaml_text = chain.back().text;
  for (std::size_t i = chain.size() - 1; i-- > 0;) study.bases.push_back(chain[i + 1].base);

  // Base: defaults <- each file's top level, root-most base first <- base --set items.
  StudySettings settings;
  TrialConfig base;
  const VisitBody doc = [&](ConfigVisitor& v) { visit_study_document(v, settings, base); };
  const StudyLayer* variants_from = nullptr;  // the nearest file that lists variants: lists replace
  for (const StudyLayer& layer : chain) {
    apply_yaml(layer.root, layer.source, doc, "", {"variants", "base"});
    if (layer.root["variants"].IsDefined()) variants_from = &layer;
  }
  std::vector<SetItem> items;
  for (const auto& text : overrides.set) items.push_back(parse_set_item(text));
  for (const auto& item : items)
    if (item.variant.empty()) apply_yaml(item.tree, item.source(), doc);
  if (overrides.trials) {
    if (*overrides.trials < 1)
      throw InputError("--trials", std::to_string(*overrides.trials) + " is out of range; expected >= 1");
    settings.trials = *overrides.trials;
  }
  if (settings.name.empty()) settings.name = file.stem().string();
  if (!valid_name(settings.name, true))
    throw InputError(file.string(), "study.name: '" + settings.name +
                                        "' is not a valid study name; expected letters, digits, '_', '-', '+', '.'");

  // Variants: base <- the variant's keys <- its --set items.
  const YamlSource& variants_src = (variants_from ? *variants_from : chain.back()).source;
  std::vector<ParsedVariant> variants =
      read_variants(variants_from ? variants_from->root["variants"] : YAML::Node(), variants_src, base);
  std::vector<std::string> names;
  for (const auto& v : variants) names.push_back(v.name);
  for (const auto& item : items) {
    if (item.variant.empty()) continue;
    ParsedVariant* target = nullptr;
    for (auto& v : variants)
      if (v.name == item.variant) target = &v;
    if (!target)
      throw InputError(item.source().name, "unknown variant '" + item.variant + "'" +
                                               did_you_mean(item.variant, names) + " (variants: " + join(names) + ")");
    apply_yaml(
        item.tree, item.source(), [&](ConfigVisitor& v) { target->config.visit_fields(v); },
        "variants." + item.variant + ".");
  }
  for (const auto& v : variants) check_cross_fields(v.config, v.where, "variant '" + v.name + "'");

  // Resolved form: study settings and base in full, each variant as its differences from the base.
  FlatValues base_flat;
  study.resolved_yaml = write_yaml(doc, 0, nullptr, nullptr);
  write_yaml([&](ConfigVisitor& v) { base.visit_fields(v); }, 0, nullptr, &base_flat);
  study.resolved_yaml += "variants:\n";
  for (auto& v : variants) {
    VariantSpec spec;
    spec.name = v.name;
    spec.controller = v.config.controller.kind;
    spec.config = v.config;
    const VisitBody body = [&](ConfigVisitor& vis) { spec.config.visit_fields(vis); };
    spec.resolved_yaml = write_yaml(body);
    spec.overrides_yaml = write_yaml(body, 0, &base_flat);
    study.resolved_yaml += "  - name: " + v.name + "\n" + write_yaml(body, 4, &base_flat);
    study.variants.push_back(std::move(spec));
  }
  study.name = settings.name;
  study.description = settings.description;
  study.seed = settings.seed;
  study.trials = settings.trials;
  study.overrides = overrides.set;
  // A learned controller's weights are part of the experiment: the model file's payload hash
  // goes into the resolved study (so into the content hash: a retrained model is another study,
  // refused on resume), and a missing or bad model file is an input error here, before any run.
  for (const auto& v : study.variants) {
    if (v.controller != "fcn" && v.controller != "rfcn") continue;
    if (v.config.controller.model.empty())
      throw InputError(file.string(), "variant '" + v.name + "': controller " + v.controller +
                                          " needs controller.model (a .nsmodel file made by `needlesteer train`)");
    std::filesystem::path model(v.config.controller.model);
    if (model.is_relative()) model = file.parent_path() / model;
    const nn::ModelFile m = nn::read_model_file(model);
    if (nn::network_kind_name(m.arch.kind) != v.controller)
      throw InputError(model.string(), "holds an " + std::string(nn::network_kind_name(m.arch.kind)) +
                                           " network; variant '" + v.name + "' has controller.kind " + v.controller);
    if (v.config.controller.guard.enabled && !m.guard)
      throw InputError(model.string(), "variant '" + v.name + "' sets controller.guard.enabled, but the model " +
                                           control::guard_missing_text());
    study.resolved_yaml += "# model of variant " + v.name + ": " + v.config.controller.model + ", payload fnv1a64 " +
                           m.payload_hash + "\n";
  }
  study.content_hash = content_hash_hex(study.resolved_yaml);
  return study;
}

}  // namespace

Study load_study(const std::filesystem::path& file, const StudyOverrides& overrides) {
  return resolve_study(read_study_chain(file), file, overrides);
}

Study load_study_text(const std::string& text, const std::string& name, const StudyOverrides& overrides) {
  StudyLayer layer;
  layer.path = name;
  layer.text = text;
  layer.source = {name, true};
  layer.root = parse_yaml(text, name);
  if (layer.root.IsNull())
    throw InputError(name, "the study text is empty; expected a mapping with study, tissue, needle, ... sections");
  if (layer.root.IsMap() && layer.root["base"].IsDefined())
    throw InputError(yaml_where(layer.root["base"], layer.source),
                     "base: a study given as text cannot inherit (a base is a file beside its study's "
                     "file, and a text has none); write the keys it needs into the study itself");
  return resolve_study({std::move(layer)}, name, overrides);
}

std::string Study::inheritance_comment() const { return bases.empty() ? "" : "# base: " + join(bases, " -> ") + "\n"; }

std::uint64_t trial_seed(std::uint64_t study_seed, int trial_index) {
  NS_CHECK(trial_index >= 0, "trial_seed: negative trial index");
  // The same mixing as Rng::for_trial: nearby seeds and indices give unrelated streams.
  std::uint64_t x = study_seed;
  std::uint64_t a = splitmix64(x) ^ (static_cast<std::uint64_t>(trial_index) * 0x8CB92BA72F3D8DD7ULL);
  return splitmix64(a);
}

}  // namespace needlesteer::study
