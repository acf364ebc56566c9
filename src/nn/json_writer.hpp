#pragma once
// The little JSON the model file needs: a writer for its header, and a strict (RFC 8259)
// checker that also hands back the exact text of each top-level member. yaml-cpp reads JSON
// but accepts much that is not JSON and cannot give a value back verbatim, and the provenance
// must round-trip byte for byte (schema/model_format.md).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/quoted_text.hpp"

namespace needlesteer::nn {

/// Compact JSON, built in document order: w.begin_object().key("a").integer(1).end_object().
/// Commas are inserted; misuse (a value without a key in an object, unbalanced ends) is a bug
/// and throws InvariantError.
class JsonWriter {
 public:
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(std::string_view name);
  JsonWriter& string(std::string_view s);  // escaped; the bytes are passed through (UTF-8)
  JsonWriter& integer(std::int64_t v);
  JsonWriter& number(double v);            // shortest text that reads back bit-exact; finite only
  JsonWriter& boolean(bool v);
  JsonWriter& raw(std::string_view json);  // a value that is already JSON, embedded verbatim
  /// The document (all containers closed).
  const std::string& str() const;

 private:
  void before_value();
  std::string out_;
  std::vector<char> open_;     // '{' or '[' per open container
  std::vector<bool> empty_;    // no member written yet, per open container
  bool after_key_ = false;
};

using needlesteer::json_quote;  // `s` as a JSON string literal (core/quoted_text.hpp)

/// Malformed JSON: what is wrong and the byte offset where it was noticed.
class JsonSyntaxError : public std::runtime_error {
 public:
  JsonSyntaxError(std::size_t offset, const std::string& what)
      : std::runtime_error("at byte " + std::to_string(offset) + ": " + what), offset_(offset) {}
  std::size_t offset() const { return offset_; }

 private:
  std::size_t offset_;
};

/// Checks that `text` is exactly one JSON object (surrounding whitespace allowed) and returns
/// its members in order: the name as written between the quotes (escapes left as they are) and
/// the exact text of the value. Throws JsonSyntaxError.
std::vector<std::pair<std::string_view, std::string_view>> json_object_members(std::string_view text);

}  // namespace needlesteer::nn
