// parse_quantity: SI numbers, units of the right dimension, clear errors for the wrong one.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/units.hpp"

namespace needlesteer {
namespace {

std::string error_of(std::string_view text, Dimension d) {
  try {
    parse_quantity(text, d);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Units, BareNumbersAreSi) {
  EXPECT_EQ(parse_quantity("0.02", Dimension::kTime), 0.02);
  EXPECT_EQ(parse_quantity("  2e11 ", Dimension::kPressure), 2e11);
  EXPECT_EQ(parse_quantity("+3", Dimension::kLength), 3.0);
  EXPECT_EQ(parse_quantity("-1.5", Dimension::kDimensionless), -1.5);
}

TEST(Units, ConvertsToSi) {
  EXPECT_DOUBLE_EQ(parse_quantity("10 mm", Dimension::kLength), 0.01);
  EXPECT_DOUBLE_EQ(parse_quantity("1 cm", Dimension::kLength), 0.01);
  EXPECT_DOUBLE_EQ(parse_quantity("8 kPa", Dimension::kPressure), 8000.0);
  EXPECT_DOUBLE_EQ(parse_quantity("200 GPa", Dimension::kPressure), 200e9);
  EXPECT_DOUBLE_EQ(parse_quantity("2 mm/s", Dimension::kVelocity), 0.002);
  EXPECT_DOUBLE_EQ(parse_quantity("20 ms", Dimension::kTime), 0.02);
  EXPECT_DOUBLE_EQ(parse_quantity("50 Hz", Dimension::kFrequency), 50.0);
  EXPECT_DOUBLE_EQ(parse_quantity("0.2 rad/s", Dimension::kAngularVelocity), 0.2);
  EXPECT_DOUBLE_EQ(parse_quantity("180 deg", Dimension::kAngle), std::numbers::pi);
  EXPECT_DOUBLE_EQ(parse_quantity("1 g/cm^3", Dimension::kDensity), 1000.0);
  EXPECT_DOUBLE_EQ(parse_quantity("2mm", Dimension::kLength), 0.002);  // no space needed
}

TEST(Units, WrongDimensionNamesExpectedUnit) {
  const std::string e = error_of("3 mm", Dimension::kPressure);
  EXPECT_NE(e.find("unit 'mm' is a length; expected a pressure"), std::string::npos) << e;
  EXPECT_NE(e.find("kPa"), std::string::npos) << e;
  EXPECT_NE(error_of("1 Hz", Dimension::kTime).find("is a frequency"), std::string::npos);
  EXPECT_NE(error_of("1 mm", Dimension::kDimensionless).find("expected a plain number"), std::string::npos);
}

TEST(Units, MalformedTextIsRejected) {
  EXPECT_NE(error_of("abc", Dimension::kLength).find("is not a number"), std::string::npos);
  EXPECT_NE(error_of("", Dimension::kLength).find("is not a number"), std::string::npos);
  EXPECT_NE(error_of("5 furlongs", Dimension::kLength).find("unknown unit 'furlongs'"), std::string::npos);
  EXPECT_NE(error_of("inf", Dimension::kLength), "");
  EXPECT_NE(error_of("nan", Dimension::kLength), "");
}

TEST(Units, EveryDimensionHasNameAndSiUnit) {
  for (int d = 0; d <= static_cast<int>(Dimension::kAcceleration); ++d) {
    const auto dim = static_cast<Dimension>(d);
    EXPECT_FALSE(dimension_name(dim).empty()) << d;
    if (dim != Dimension::kDimensionless) {
      EXPECT_FALSE(si_unit(dim).empty()) << d;
      // The SI symbol itself parses with factor 1.
      EXPECT_EQ(parse_quantity("2.5 " + std::string(si_unit(dim)), dim), 2.5) << si_unit(dim);
    }
  }
}

}  // namespace
}  // namespace needlesteer
