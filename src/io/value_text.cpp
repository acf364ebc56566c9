#include "io/value_text.hpp"
#include "core/layers.hpp"

#include <array>
#include <charconv>
#include <cmath>

#include "core/parameter_draw.hpp"
#include "core/quoted_text.hpp"

namespace needlesteer::io {

std::string format_number(double x) {
  std::array<char, 64> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  if (ec != std::errc()) return "nan";
  std::string s(buf.data(), end);
  if (s == "-0") s = "0";  // one spelling of zero keeps the resolved text (and hash) canonical
  return s;
}

std::string format_bounds(const Bounds& b, std::string_view unit) {
  // Built by appending: GCC 12 warns falsely (-Wrestrict, bug 105329) on "literal" + string.
  std::string u;
  if (!unit.empty()) u.append(" ").append(unit);
  const bool has_lo = std::isfinite(b.lo), has_hi = std::isfinite(b.hi);
  if (has_lo && has_hi)
    return std::string("in ") + (b.lo_open ? "(" : "[") + format_number(b.lo) + ", " + format_number(b.hi) +
           (b.hi_open ? ")" : "]") + u;
  if (has_lo) return std::string(b.lo_open ? "> " : ">= ") + format_number(b.lo) + u;
  if (has_hi) return std::string(b.hi_open ? "< " : "<= ") + format_number(b.hi) + u;
  return "any";
}

namespace {
bool plain_safe(std::string_view s) {
  if (s.empty()) return false;
  const char c0 = s.front();
  if (!((c0 >= 'a' && c0 <= 'z') || (c0 >= 'A' && c0 <= 'Z'))) return false;
  for (const char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.' || c == '/' || c == '+';
    if (!ok) return false;
  }
  // Words other YAML readers turn into booleans or null stay quoted.
  std::string low;
  for (const char c : s) low += static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  for (const char* w : {"true", "false", "yes", "no", "on", "off", "y", "n", "null"})
    if (low == w) return false;
  return true;
}
}  // namespace

std::string yaml_string(std::string_view s) {
  if (plain_safe(s)) return std::string(s);
  return quoted(s, QuoteSyntax::kYaml);
}

std::string format_list(const std::vector<std::string>& items) {
  std::string s = "[";  // appended: GCC 12 warns falsely (-Wrestrict, bug 105329) on "literal" + string
  for (std::size_t i = 0; i < items.size(); ++i) s.append(i ? ", " : "").append(items[i]);
  return s.append("]");
}

std::string format_vector3(const Vec3& v) {
  std::string s = "[";
  s.append(format_number(v.x())).append(", ").append(format_number(v.y())).append(", ");
  return s.append(format_number(v.z())).append("]");
}

std::string format_draw(const ParameterDraw& d) {
  if (d.kind == DrawKind::kUnitVector) return "{unit_vector: any}";
  const auto w = static_cast<std::size_t>(d.width);
  std::vector<std::string> items;
  for (std::size_t i = 0; i + w <= d.values.size(); i += w)
    items.push_back(w == 3 ? format_vector3(Vec3(d.values[i], d.values[i + 1], d.values[i + 2]))
                           : format_number(d.values[i]));
  const char* name = d.kind == DrawKind::kUniform      ? "uniform"
                     : d.kind == DrawKind::kLogUniform ? "log_uniform"
                                                       : "choice";
  return "{" + std::string(name) + ": " + format_list(items) + "}";
}

}  // namespace needlesteer::io
