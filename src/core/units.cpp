#include "core/units.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/text.hpp"

namespace needlesteer {
namespace {

struct UnitDef {
  std::string_view symbol;
  Dimension dim;
  double to_si;
};

constexpr double kDeg = std::numbers::pi / 180.0;

// Accepted unit spellings. Kept explicit (no prefix algebra) so error messages stay exact.
constexpr std::array kUnits = {
    UnitDef{"m", Dimension::kLength, 1.0},
    UnitDef{"cm", Dimension::kLength, 1e-2},
    UnitDef{"mm", Dimension::kLength, 1e-3},
    UnitDef{"um", Dimension::kLength, 1e-6},
    UnitDef{"s", Dimension::kTime, 1.0},
    UnitDef{"ms", Dimension::kTime, 1e-3},
    UnitDef{"us", Dimension::kTime, 1e-6},
    UnitDef{"min", Dimension::kTime, 60.0},
    UnitDef{"kg", Dimension::kMass, 1.0},
    UnitDef{"g", Dimension::kMass, 1e-3},
    UnitDef{"Pa", Dimension::kPressure, 1.0},
    UnitDef{"kPa", Dimension::kPressure, 1e3},
    UnitDef{"MPa", Dimension::kPressure, 1e6},
    UnitDef{"GPa", Dimension::kPressure, 1e9},
    UnitDef{"m/s", Dimension::kVelocity, 1.0},
    UnitDef{"cm/s", Dimension::kVelocity, 1e-2},
    UnitDef{"mm/s", Dimension::kVelocity, 1e-3},
    UnitDef{"rad", Dimension::kAngle, 1.0},
    UnitDef{"deg", Dimension::kAngle, kDeg},
    UnitDef{"mrad", Dimension::kAngle, 1e-3},
    UnitDef{"rad/s", Dimension::kAngularVelocity, 1.0},
    UnitDef{"deg/s", Dimension::kAngularVelocity, kDeg},
    UnitDef{"Hz", Dimension::kFrequency, 1.0},
    UnitDef{"kHz", Dimension::kFrequency, 1e3},
    UnitDef{"N", Dimension::kForce, 1.0},
    UnitDef{"mN", Dimension::kForce, 1e-3},
    UnitDef{"kg/m^3", Dimension::kDensity, 1.0},
    UnitDef{"g/cm^3", Dimension::kDensity, 1e3},
    UnitDef{"N/m", Dimension::kStiffness, 1.0},
    UnitDef{"N/mm", Dimension::kStiffness, 1e3},
    UnitDef{"N s/m", Dimension::kDamping, 1.0},
    UnitDef{"N s/m^2", Dimension::kViscosity, 1.0},
    UnitDef{"m/s^2", Dimension::kAcceleration, 1.0},
};

std::string expected_text(Dimension d) {
  if (d == Dimension::kDimensionless) return "a plain number";
  std::string list;
  for (const auto& u : kUnits)
    if (u.dim == d) list += (list.empty() ? "" : ", ") + std::string(u.symbol);
  return "a " + std::string(dimension_name(d)) + " (SI number in " + std::string(si_unit(d)) +
         ", or a string with one of: " + list + ")";
}

}  // namespace

std::string_view si_unit(Dimension d) {
  switch (d) {
    case Dimension::kDimensionless: return "";
    case Dimension::kLength: return "m";
    case Dimension::kTime: return "s";
    case Dimension::kMass: return "kg";
    case Dimension::kPressure: return "Pa";
    case Dimension::kVelocity: return "m/s";
    case Dimension::kAngle: return "rad";
    case Dimension::kAngularVelocity: return "rad/s";
    case Dimension::kFrequency: return "Hz";
    case Dimension::kForce: return "N";
    case Dimension::kDensity: return "kg/m^3";
    case Dimension::kStiffness: return "N/m";
    case Dimension::kDamping: return "N s/m";
    case Dimension::kViscosity: return "N s/m^2";
    case Dimension::kAcceleration: return "m/s^2";
  }
  return "";
}

std::string_view dimension_name(Dimension d) {
  switch (d) {
    case Dimension::kDimensionless: return "dimensionless number";
    case Dimension::kLength: return "length";
    case Dimension::kTime: return "time";
    case Dimension::kMass: return "mass";
    case Dimension::kPressure: return "pressure";
    case Dimension::kVelocity: return "velocity";
    case Dimension::kAngle: return "angle";
    case Dimension::kAngularVelocity: return "angular velocity";
    case Dimension::kFrequency: return "frequency";
    case Dimension::kForce: return "force";
    case Dimension::kDensity: return "density";
    case Dimension::kStiffness: return "stiffness";
    case Dimension::kDamping: return "damping";
    case Dimension::kViscosity: return "viscosity";
    case Dimension::kAcceleration: return "acceleration";
  }
  return "";
}

double parse_quantity(std::string_view text, Dimension expected) {
  std::string_view s = trim(text);
  double value = 0.0;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (!s.empty() && *first == '+') ++first;
  auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || ptr == first)
    throw std::invalid_argument("'" + std::string(text) + "' is not a number; expected " + expected_text(expected));
  if (!std::isfinite(value)) throw std::invalid_argument("'" + std::string(text) + "' is not finite");
  std::string_view unit = trim(std::string_view(ptr, static_cast<size_t>(last - ptr)));
  if (unit.empty()) return value;  // bare number: SI
  for (const auto& u : kUnits) {
    if (u.symbol != unit) continue;
    if (u.dim != expected)
      throw std::invalid_argument("unit '" + std::string(unit) + "' is a " + std::string(dimension_name(u.dim)) +
                                  "; expected " + expected_text(expected));
    return value * u.to_si;
  }
  throw std::invalid_argument("unknown unit '" + std::string(unit) + "'; expected " + expected_text(expected));
}

}  // namespace needlesteer
