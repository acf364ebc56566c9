#include "study/reference_table.hpp"
#include "core/layers.hpp"

#include "io/key_suggestion.hpp"
#include "io/value_text.hpp"

namespace needlesteer::study {
namespace {

// A table cell: '|' escaped, line breaks as spaces.
std::string cell(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

}  // namespace

std::string markdown_code(const std::string& s) { return "`" + s + "`"; }

void ReferenceWriter::quantity(std::string_view k, double& value, Dimension dim, Bounds b, Doc d) {
  const std::string unit(si_unit(dim));
  add(k, "number", unit.empty() ? "-" : unit, format_number(value), format_bounds(b), d);
}

void ReferenceWriter::vector3(std::string_view k, Vec3& value, Dimension dim, Doc d) {
  const std::string unit(si_unit(dim));
  add(k, "[x, y, z]", unit.empty() ? "-" : unit, format_vector3(value), "any", d);
}

void ReferenceWriter::integer(std::string_view k, int& value, Bounds b, Doc d) {
  add(k, "integer", "-", std::to_string(value), format_bounds(b), d);
}

void ReferenceWriter::seed(std::string_view k, unsigned long long& value, Doc d) {
  add(k, "integer", "-", std::to_string(value), "in [0, 2^64)", d);
}

void ReferenceWriter::flag(std::string_view k, bool& value, Doc d) {
  add(k, "flag", "-", value ? "true" : "false", "true, false", d);
}

void ReferenceWriter::text(std::string_view k, std::string& value, Doc d) {
  add(k, "string", "-", value.empty() ? "\"\"" : yaml_string(value), "any", d);
}

void ReferenceWriter::choice(std::string_view k, std::string& value, std::initializer_list<std::string_view> options,
                             Doc d) {
  std::vector<std::string> opts;
  for (const auto o : options) opts.push_back(markdown_code(std::string(o)));
  add(k, "choice", "-", yaml_string(value), join(opts), d);
}

void ReferenceWriter::text_list(std::string_view k, std::vector<std::string>& value, ListItems items,
                                std::span<const std::string> options, Doc d) {
  std::vector<std::string> def, opts;
  for (const auto& x : value) def.push_back(yaml_string(x));
  for (const auto& o : options) opts.push_back(markdown_code(o));
  add(k, std::string(items.type), "-", format_list(def), opts.empty() ? std::string(items.allowed) : join(opts), d);
}

void ReferenceWriter::integer_list(std::string_view k, std::vector<int>& value, ListItems items, Bounds, Doc d) {
  std::vector<std::string> def;
  for (const int x : value) def.push_back(std::to_string(x));
  add(k, std::string(items.type), "-", format_list(def), std::string(items.allowed), d);
}

void ReferenceWriter::section(std::string_view k, Doc d, const std::function<void(ConfigVisitor&)>& body) {
  const std::string path = prefix_ + std::string(k);
  tables_.push_back({path, std::string(d.text), {}});
  ReferenceWriter child(tables_, tables_.size() - 1, path + ".");
  body(child);
}

void ReferenceWriter::add(std::string_view k, std::string type, std::string unit, std::string def, std::string allowed,
                          Doc d) {
  tables_[table_].rows.push_back({prefix_ + std::string(k), std::move(type), std::move(unit), std::move(def),
                                  std::move(allowed), std::string(d.text), std::string(d.source)});
}

std::vector<ReferenceTable> reference_tables(const std::function<void(ConfigVisitor&)>& body) {
  std::vector<ReferenceTable> tables{{"", "", {}}};
  ReferenceWriter writer(tables, 0, "");
  body(writer);
  return tables;
}

std::string render_reference_tables(const std::vector<ReferenceTable>& tables) {
  std::string out;
  for (const auto& t : tables) {
    if (t.rows.empty()) continue;
    out += "\n### " + markdown_code(t.path) + "\n\n" + t.doc + ".\n\n";
    out += "| key | type | unit | default | allowed | meaning | default from |\n";
    out += "|---|---|---|---|---|---|---|\n";
    for (const auto& r : t.rows)
      out += "| " + markdown_code(r.key) + " | " + r.type + " | " + cell(r.unit) + " | " + markdown_code(cell(r.def)) +
             " | " + cell(r.allowed) + " | " + cell(r.meaning) + " | " + cell(r.source) + " |\n";
  }
  return out;
}

}  // namespace needlesteer::study
