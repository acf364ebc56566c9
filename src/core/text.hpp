#pragma once
// Small text helpers every layer uses (core: units.cpp parses with them).
#include <string_view>

namespace needlesteer {

/// `s` without the leading and trailing characters of `blanks` (spaces and tabs unless told).
constexpr std::string_view trim(std::string_view s, std::string_view blanks = " \t") {
  const std::size_t b = s.find_first_not_of(blanks);
  if (b == std::string_view::npos) return {};
  return s.substr(b, s.find_last_not_of(blanks) - b + 1);
}

}  // namespace needlesteer
