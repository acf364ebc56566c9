#include "io/yaml_file.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cstdio>

#include "core/error.hpp"

namespace needlesteer::io {

std::size_t first_invalid_utf8(std::string_view text) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  std::size_t i = 0;
  while (i < text.size()) {
    const unsigned c = byte(i);
    int n = 0;                      // continuation bytes
    unsigned lo = 0x80, hi = 0xBF;  // allowed range of the first continuation byte
    if (c < 0x80) {
      ++i;
      continue;
    }
    if (c >= 0xC2 && c <= 0xDF) n = 1;
    else if (c == 0xE0) n = 2, lo = 0xA0;
    else if (c == 0xED) n = 2, hi = 0x9F;  // no UTF-16 surrogates
    else if (c >= 0xE1 && c <= 0xEF) n = 2;
    else if (c == 0xF0) n = 3, lo = 0x90;
    else if (c == 0xF4) n = 3, hi = 0x8F;  // nothing above U+10FFFF
    else if (c >= 0xF1 && c <= 0xF3) n = 3;
    else return i;  // a continuation byte alone, an overlong lead, or 0xF5..0xFF
    if (i + static_cast<std::size_t>(n) >= text.size()) return i;  // cut short by the end
    for (int k = 1; k <= n; ++k) {
      const unsigned b = byte(i + static_cast<std::size_t>(k));
      if (k == 1 ? (b < lo || b > hi) : (b < 0x80 || b > 0xBF)) return i;
    }
    i += static_cast<std::size_t>(n) + 1;
  }
  return std::string_view::npos;
}

YAML::Node parse_yaml(const std::string& text, const std::string& file) {
  if (const std::size_t bad = first_invalid_utf8(text); bad != std::string_view::npos) {
    const std::size_t line_start = text.rfind('\n', bad == 0 ? 0 : bad - 1);
    const std::size_t line =
        1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(bad), '\n'));
    const std::size_t column = bad - (line_start == std::string::npos || bad == 0 ? 0 : line_start + 1) + 1;
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned char>(text[bad]));
    throw InputError(file + ":" + std::to_string(line) + ":" + std::to_string(column),
                     std::string("not UTF-8 text (byte ") + hex + "); save the file as UTF-8");
  }
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1),
                     "malformed YAML: " + e.msg);
  }
}

}  // namespace needlesteer::io
