#include "core/quoted_text.hpp"

namespace needlesteer {

std::string quoted(std::string_view s, QuoteSyntax syntax) {
  static constexpr char kHex[] = "0123456789abcdef";
  const bool json = syntax == QuoteSyntax::kJson;
  std::string q;
  q.reserve(s.size() + 2);
  q += '"';
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      q += '\\';
      q += c;
    } else if (c == '\n') {
      q += "\\n";
    } else if (c == '\r') {
      q += "\\r";
    } else if (c == '\t') {
      q += "\\t";
    } else if (json && c == '\b') {
      q += "\\b";
    } else if (json && c == '\f') {
      q += "\\f";
    } else if (u < 0x20) {
      q += json ? "\\u00" : "\\x";
      q += kHex[u >> 4];
      q += kHex[u & 0xF];
    } else {
      q += c;
    }
  }
  q += '"';
  return q;
}

}  // namespace needlesteer
