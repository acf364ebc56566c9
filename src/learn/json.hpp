#pragma once
// A minimal JSON writer for the provenance, datasets_json and test_rmse_json texts: objects
// keep insertion order, strings are json_quote()d (core/quoted_text.hpp), numbers are the shortest
// text that reads back exactly (NaN -> null).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/quoted_text.hpp"

namespace needlesteer::learn {

std::string json_number(double x);
/// "[a, b]" from items already in JSON.
std::string json_array(const std::vector<std::string>& items);

class JsonObject {
 public:
  JsonObject& raw(std::string_view key, const std::string& json);
  JsonObject& str(std::string_view key, std::string_view value) { return raw(key, json_quote(value)); }
  JsonObject& num(std::string_view key, double value) { return raw(key, json_number(value)); }
  JsonObject& integer(std::string_view key, std::int64_t value) { return raw(key, std::to_string(value)); }
  std::string dump() const { return "{" + body_ + "}"; }

 private:
  std::string body_;
};

}  // namespace needlesteer::learn
