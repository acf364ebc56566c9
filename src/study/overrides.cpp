#include "study/overrides.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "core/error.hpp"
#include "core/text.hpp"
#include "io/yaml_file.hpp"

namespace needlesteer::study {
namespace {

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

YAML::Node value_node(const std::string& value) {
  // A YAML value ("[0, 1, 0]", "8 kPa", "true"); text that is not valid YAML stays a string.
  try {
    YAML::Node n = YAML::Load(value);
    if (n.IsDefined()) return n;
  } catch (const YAML::Exception&) {
  }
  return YAML::Node(value);
}

}  // namespace

SetItem parse_set_item(const std::string& item) {
  // Bytes that are not UTF-8 would reach the database's TEXT columns (as from a file: yaml_file.hpp).
  if (const std::size_t bad = first_invalid_utf8(item); bad != std::string_view::npos) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned char>(item[bad]));
    std::string shown;  // the item with each bad byte as '?', so that the message is UTF-8 itself
    for (std::string_view rest = item; !rest.empty();) {
      const std::size_t k = std::min(first_invalid_utf8(rest), rest.size());
      shown.append(rest.substr(0, k));
      if (k == rest.size()) break;
      shown += '?';
      rest.remove_prefix(k + 1);
    }
    throw InputError("--set '" + shown + "'",
                     "not UTF-8 text (byte " + std::string(hex) + " at column " + std::to_string(bad + 1) + ")");
  }
  const std::string where = "--set '" + item + "'";
  const std::size_t eq = item.find('=');
  if (eq == std::string::npos)
    throw InputError(where, "expected key.path=value (e.g. tissue.material.young_modulus=8 kPa)");
  SetItem s;
  s.text = item;
  const std::string path(trim(std::string_view(item).substr(0, eq)));
  std::vector<std::string> parts = split_path(path);
  for (const auto& p : parts)
    if (p.empty()) throw InputError(where, "the key path '" + path + "' has an empty part; expected key.path=value");
  if (parts.front() == "variants") {
    if (parts.size() < 3) throw InputError(where, "expected variants.<name>.key.path=value");
    s.variant = parts[1];
    parts.erase(parts.begin(), parts.begin() + 2);
  }
  for (std::size_t i = 0; i < parts.size(); ++i) s.path += (i ? "." : "") + parts[i];
  YAML::Node leaf = value_node(std::string(trim(std::string_view(item).substr(eq + 1))));
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
    YAML::Node m(YAML::NodeType::Map);
    m[*it] = leaf;
    leaf = m;
  }
  s.tree = leaf;
  return s;
}

}  // namespace needlesteer::study
