#pragma once
#include "core/layers.hpp"
// A table of text cells written as CSV (RFC 4180 quoting) or as a GitHub Markdown table.
#include <filesystem>
#include <string>
#include <vector>

namespace needlesteer::report {

struct TextTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

/// Numbers in CSV: 10 significant digits (enough to compare with SQL to 1e-9 relative); NaN -> "".
std::string csv_number(double v);
/// Numbers for reading: fixed with `decimals` digits; NaN -> "-".
std::string fixed_number(double v, int decimals);

std::string to_csv(const TextTable& t);
std::string to_markdown(const TextTable& t);
/// Writes text to a file; throws std::runtime_error on failure.
void write_text_file(const std::filesystem::path& file, const std::string& text);

}  // namespace needlesteer::report
