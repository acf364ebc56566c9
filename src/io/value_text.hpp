#pragma once
#include "core/layers.hpp"
// Text forms of config values shared by the YAML writer, the parser's messages and the
// study reference, so all three print a value the same way.
#include <string>
#include <string_view>
#include <vector>

#include "core/config.hpp"

namespace needlesteer::io {

/// Shortest text that parses back to exactly `x` ("0.02", "2e+11", "15000").
std::string format_number(double x);

/// "> 0", ">= 1", "in (-1, 0.5)", "any"; `unit` (may be empty) follows each number.
std::string format_bounds(const Bounds& b, std::string_view unit = "");

/// A string as a YAML scalar: plain when unambiguous ("open-loop", "y-"), else double-quoted.
std::string yaml_string(std::string_view s);

/// "[a, b, c]": texts as a YAML flow list.
std::string format_list(const std::vector<std::string>& items);

/// "[x, y, z]" with format_number.
std::string format_vector3(const Vec3& v);

/// A per-trial draw as YAML reads it back: "{uniform: [5000, 50000]}", "{unit_vector: any}".
std::string format_draw(const ParameterDraw& d);

}  // namespace needlesteer::io
