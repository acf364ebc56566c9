#include "report/text_table.hpp"
#include "core/layers.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace needlesteer::report {
namespace {

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

std::string join_row(const std::vector<std::string>& cells, bool csv) {
  std::string line = csv ? "" : "|";
  for (size_t i = 0; i < cells.size(); ++i) {
    if (csv) {
      if (i) line += ',';
      line += csv_cell(cells[i]);
    } else {
      line.append(" ").append(cells[i]).append(" |");
    }
  }
  return line + "\n";
}

}  // namespace

std::string csv_number(double v) {
  if (!std::isfinite(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string fixed_number(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string to_csv(const TextTable& t) {
  std::string out = join_row(t.header, true);
  for (const auto& r : t.rows) out += join_row(r, true);
  return out;
}

std::string to_markdown(const TextTable& t) {
  std::string out = join_row(t.header, false);
  out += "|";
  for (size_t i = 0; i < t.header.size(); ++i) out += i == 0 ? " --- |" : " ---: |";
  out += "\n";
  for (const auto& r : t.rows) out += join_row(r, false);
  return out;
}

void write_text_file(const std::filesystem::path& file, const std::string& text) {
  std::ofstream f(file, std::ios::binary);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace needlesteer::report
