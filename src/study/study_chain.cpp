#include "study/study_chain.hpp"
#include "core/layers.hpp"

#include <system_error>

#include "core/error.hpp"
#include "io/file.hpp"
#include "io/yaml_file.hpp"

namespace needlesteer::study {
namespace {

std::filesystem::path identity(const std::filesystem::path& p) {
  std::error_code ec;
  const std::filesystem::path c = std::filesystem::weakly_canonical(p, ec);
  return ec ? p.lexically_normal() : c;
}

// Reads `file` and, first, its bases; `stack` holds the files being read (child before base),
// so that a base already on it closes a cycle.
void read_into(const std::filesystem::path& file, std::vector<StudyLayer>& out, std::vector<StudyLayer>& stack) {
  StudyLayer layer;
  layer.path = file;
  layer.text = read_input_file(file, "study file");
  layer.source = {file.string(), true};
  layer.root = parse_yaml(layer.text, layer.source.name);
  if (layer.root.IsNull())
    throw InputError(layer.source.name,
                     "the study file is empty; expected a mapping with study, tissue, needle, ... sections");
  // Not a mapping: no base; the reader reports the file's shape.
  if (!layer.root.IsMap() || !layer.root["base"].IsDefined()) {
    out.push_back(std::move(layer));
    return;
  }
  const YAML::Node base = layer.root["base"];
  const std::string where = yaml_where(base, layer.source);
  if (!base.IsScalar() || base.Scalar().empty())
    throw InputError(where,
                     "base: expected the path of the study file this one inherits from (relative to "
                     "this file's folder, e.g. base: gel_straight.yaml)");
  layer.base = base.Scalar();
  std::filesystem::path next(layer.base);
  if (next.is_relative()) next = file.parent_path() / next;
  const std::filesystem::path id = identity(next);
  stack.push_back(layer);
  for (std::size_t i = 0; i < stack.size(); ++i) {
    if (identity(stack[i].path) != id) continue;
    std::string cycle;
    for (std::size_t k = i; k < stack.size(); ++k) cycle += stack[k].path.string() + " -> ";
    throw InputError(where, "base: '" + layer.base + "' makes a cycle (" + cycle + next.string() +
                                "); a study cannot inherit from itself");
  }
  std::error_code ec;
  if (!std::filesystem::exists(next, ec))
    throw InputError(where, "base: no file " + next.string() +
                                " (a base path is relative to the folder of the "
                                "file that names it)");
  try {
    read_into(next, out, stack);
  } catch (const InputError& e) {
    // A base that cannot be read at all is this line's error; one with a bad key keeps its own place.
    if (e.where() != next.string()) throw;
    throw InputError(where, "base: " + std::string(e.what()));
  }
  stack.pop_back();
  out.push_back(std::move(layer));
}

}  // namespace

std::vector<StudyLayer> read_study_chain(const std::filesystem::path& file) {
  std::vector<StudyLayer> out, stack;
  read_into(file, out, stack);
  return out;
}

}  // namespace needlesteer::study
