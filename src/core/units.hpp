#pragma once
// Physical quantities in study files: SI numbers, or strings with a unit ("10 mm", "8 kPa",
// "2 mm/s", "0.2 rad/s", "200 GPa", "50 Hz", "20 ms", "30 deg"). Everything inside is SI.
#include <string>
#include <string_view>

namespace needlesteer {

enum class Dimension {
  kDimensionless,
  kLength,           // m
  kTime,             // s
  kMass,             // kg
  kPressure,         // Pa (also Young's modulus)
  kVelocity,         // m/s
  kAngle,            // rad
  kAngularVelocity,  // rad/s
  kFrequency,        // Hz
  kForce,            // N
  kDensity,          // kg/m^3
  kStiffness,        // N/m
  kDamping,          // N s/m (viscous friction per unit length is N s/m^2: kViscosity)
  kViscosity,        // N s/m^2
  kAcceleration,     // m/s^2
};

/// SI unit symbol of a dimension ("m", "Pa", "rad/s", "" for dimensionless).
std::string_view si_unit(Dimension d);
/// Human name of a dimension ("length", "pressure", ...).
std::string_view dimension_name(Dimension d);

/// Parses "<number> [unit]" into SI. A bare number is taken as SI. Throws std::invalid_argument
/// with a message naming the expected unit when the text is malformed or has the wrong dimension
/// (callers add the key and the file position).
double parse_quantity(std::string_view text, Dimension expected);

}  // namespace needlesteer
