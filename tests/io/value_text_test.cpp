// Number formatting round-trips exactly; suggestions pick plausible typos only.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <charconv>
#include <cmath>

#include "core/rng.hpp"
#include "io/key_suggestion.hpp"
#include "io/value_text.hpp"

namespace needlesteer::io {
namespace {

TEST(ValueText, NumbersRoundTripExactly) {
  Rng rng(7);
  for (int i = 0; i < 2000; ++i) {
    const double x = std::ldexp(rng.uniform(-1.0, 1.0), static_cast<int>(rng.uniform(-60, 60)));
    const std::string s = format_number(x);
    double back = 0.0;
    std::from_chars(s.data(), s.data() + s.size(), back);
    ASSERT_EQ(back, x) << s;
  }
  EXPECT_EQ(format_number(0.02), "0.02");
  EXPECT_EQ(format_number(15000), "15000");
  EXPECT_EQ(format_number(-0.0), "0");
}

TEST(ValueText, Bounds) {
  EXPECT_EQ(format_bounds(Bounds::positive(), "Pa"), "> 0 Pa");
  EXPECT_EQ(format_bounds(Bounds::at_least(1)), ">= 1");
  EXPECT_EQ(format_bounds(Bounds::open(-1, 0.5)), "in (-1, 0.5)");
  EXPECT_EQ(format_bounds(Bounds::closed(0, 1.2), "rad"), "in [0, 1.2] rad");
  EXPECT_EQ(format_bounds(Bounds::any()), "any");
}

TEST(ValueText, YamlStrings) {
  EXPECT_EQ(yaml_string("open-loop"), "open-loop");
  EXPECT_EQ(yaml_string("y-"), "y-");
  EXPECT_EQ(yaml_string(""), "\"\"");
  EXPECT_EQ(yaml_string("yes"), "\"yes\"");
  EXPECT_EQ(yaml_string("3mm"), "\"3mm\"");
  EXPECT_EQ(yaml_string("a \"b\": c\n"), "\"a \\\"b\\\": c\\n\"");
}

TEST(KeySuggestion, EditDistance) {
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("needel", "needle"), 1u);  // transposition
  EXPECT_EQ(edit_distance("Dt", "dt"), 0u);
}

TEST(KeySuggestion, SuggestsOnlyCloseKeys) {
  const std::vector<std::string> keys{"young_modulus", "poisson_ratio", "density"};
  EXPECT_EQ(closest_match("youngs_modulus", keys).value_or(""), "young_modulus");
  EXPECT_EQ(closest_match("densty", keys).value_or(""), "density");
  EXPECT_FALSE(closest_match("E", keys).has_value());
  EXPECT_EQ(did_you_mean("xyz", keys), "");
}

}  // namespace
}  // namespace needlesteer::io
