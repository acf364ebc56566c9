#pragma once
// Double-quoted string literals for the JSON and YAML the program writes: one escaper, so every
// writer treats quotes, control bytes and UTF-8 alike.
#include <string>
#include <string_view>

namespace needlesteer {

/// How control bytes other than \n \r \t are written.
enum class QuoteSyntax {
  kJson,  // \b \f, else \u00XX (RFC 8259)
  kYaml,  // \xXX: the resolved study text is hashed, so its spelling stays as it was
};

/// `s` in double quotes: `"` and `\` backslashed, \n \r \t by name, other bytes below 0x20 as
/// `syntax` says, all other bytes (UTF-8 included) as they are.
std::string quoted(std::string_view s, QuoteSyntax syntax);

/// `s` as a JSON string literal, quotes included.
inline std::string json_quote(std::string_view s) { return quoted(s, QuoteSyntax::kJson); }

}  // namespace needlesteer
