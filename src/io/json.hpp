#pragma once
#include "core/layers.hpp"
// JSON: one library (nlohmann/json) and one text form. Every JSON text the program writes (the
// model header, the training provenance and columns, `results --json`, the paired comparison)
// goes through json_text, so numbers are spelled alike everywhere and a model written twice is
// the same bytes; every JSON text it reads goes through parse_json.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace needlesteer::io {

/// A JSON value whose objects keep their members in insertion (document) order: the order of
/// the model header's members is part of its bytes.
using Json = nlohmann::ordered_json;

enum class JsonLayout {
  kCompact,   // {"a":1,"b":[2,3]}: the model file's header
  kSpaced,    // {"a": 1, "b": [2, 3]}: the provenance and training_run's JSON columns
  kIndented,  // a container holding a non-empty container: one member per line (two-space
              // indent); any other container spaced on one line: `results --json`
};

/// `value` as text. Integers in decimal; doubles as json_number writes them; strings with `"`,
/// `\` and control bytes escaped, other bytes as they are, invalid UTF-8 replaced by U+FFFD (so
/// the text is always JSON).
std::string json_text(const Json& value, JsonLayout layout);

/// A double as JSON text: the shortest text that reads back bit-exact (std::to_chars), -0 as 0
/// (one spelling of zero), NaN and infinities as null.
std::string json_number(double x);

/// Malformed JSON: what is wrong and the byte offset where it was noticed.
class JsonSyntaxError : public std::runtime_error {
 public:
  JsonSyntaxError(std::size_t offset, const std::string& what) : std::runtime_error(what), offset_(offset) {}
  std::size_t offset() const { return offset_; }

 private:
  std::size_t offset_;
};

/// A parsed JSON text and, when it is an object, each top-level member's name and the exact text
/// of its value (a view into the parsed text), in document order.
struct JsonDocument {
  Json value;
  std::vector<std::pair<std::string, std::string_view>> members;
};

/// Parses `text` as exactly one JSON value (RFC 8259: surrounding whitespace allowed, no
/// comments, UTF-8). Throws JsonSyntaxError when it is not, when it nests deeper than 256
/// (refused before it is built), or when an object has a name twice (JSON leaves its meaning open).
JsonDocument parse_json(std::string_view text);

}  // namespace needlesteer::io
