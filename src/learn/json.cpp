#include "learn/json.hpp"

#include <cmath>

#include "study/value_text.hpp"

namespace needlesteer::learn {

std::string json_number(double x) { return std::isfinite(x) ? format_number(x) : "null"; }

std::string json_array(const std::vector<std::string>& items) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
  return out + "]";
}

JsonObject& JsonObject::raw(std::string_view key, const std::string& json) {
  if (!body_.empty()) body_ += ", ";
  body_ += json_quote(key) + ": " + json;
  return *this;
}

}  // namespace needlesteer::learn
