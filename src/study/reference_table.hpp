#pragma once
#include "core/layers.hpp"
// The key tables of the generated file references (schema/study.md, schema/train.md): a
// ConfigVisitor that lists the keys a visit_fields() visits, and their markdown.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "core/config.hpp"

namespace needlesteer::study {

/// One key of a reference table.
struct ReferenceRow {
  std::string key, type, unit, def, allowed, meaning, source;
};

/// One section: its key path, its doc text and its keys.
struct ReferenceTable {
  std::string path, doc;
  std::vector<ReferenceRow> rows;
};

/// Adds a row to tables[table] per visited key (paths prefixed by `prefix`) and a new table per
/// nested section.
class ReferenceWriter final : public ConfigVisitor {
 public:
  ReferenceWriter(std::vector<ReferenceTable>& tables, std::size_t table, std::string prefix)
      : tables_(tables), table_(table), prefix_(std::move(prefix)) {}

  void quantity(std::string_view k, double& value, Dimension dim, Bounds b, Doc d) override;
  void vector3(std::string_view k, Vec3& value, Dimension dim, Doc d) override;
  void integer(std::string_view k, int& value, Bounds b, Doc d) override;
  void seed(std::string_view k, unsigned long long& value, Doc d) override;
  void flag(std::string_view k, bool& value, Doc d) override;
  void text(std::string_view k, std::string& value, Doc d) override;
  void choice(std::string_view k, std::string& value, std::initializer_list<std::string_view> options, Doc d) override;
  void text_list(std::string_view k, std::vector<std::string>& value, ListItems items,
                 std::span<const std::string> options, Doc d) override;
  void integer_list(std::string_view k, std::vector<int>& value, ListItems items, Bounds b, Doc d) override;
  void section(std::string_view k, Doc d, const std::function<void(ConfigVisitor&)>& body) override;

 private:
  void add(std::string_view k, std::string type, std::string unit, std::string def, std::string allowed, Doc d);

  std::vector<ReferenceTable>& tables_;
  std::size_t table_;
  std::string prefix_;
};

/// The tables of what `body` visits: one per section, in visiting order, after a first one
/// without a path for the keys outside any section.
std::vector<ReferenceTable> reference_tables(const std::function<void(ConfigVisitor&)>& body);

/// "`s`": how the tables write keys, defaults and options.
std::string markdown_code(const std::string& s);

/// The tables with rows as markdown ("### `path`", the doc, the key table).
std::string render_reference_tables(const std::vector<ReferenceTable>& tables);

}  // namespace needlesteer::study
