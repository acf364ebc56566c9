// Per-trial drawn parameters: each distribution's support and shape, the per-key streams, and
// setting the values into a config by key path.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/parameter_draw.hpp"

namespace needlesteer {
namespace {

ParameterDraw make(DrawKind kind, std::vector<double> values, int width = 1, bool integer = false) {
  ParameterDraw d;
  d.kind = kind;
  d.values = std::move(values);
  d.width = width;
  d.integer = integer;
  return d;
}

TEST(ParameterDraw, UniformStaysInItsRangeAndFillsIt) {
  const ParameterDraw d = make(DrawKind::kUniform, {5e3, 50e3});
  Rng rng(7);
  int low_half = 0;
  for (int i = 0; i < 4000; ++i) {
    const double x = d.draw(rng)[0];
    ASSERT_GE(x, 5e3);
    ASSERT_LT(x, 50e3);
    low_half += x < 27.5e3;
  }
  EXPECT_NEAR(low_half / 4000.0, 0.5, 0.03);
}

TEST(ParameterDraw, LogUniformHasItsMedianAtTheGeometricMean) {
  const ParameterDraw d = make(DrawKind::kLogUniform, {5e3, 50e3});
  Rng rng(8);
  int below = 0;
  for (int i = 0; i < 4000; ++i) {
    const double x = d.draw(rng)[0];
    ASSERT_GE(x, 5e3 * (1 - 1e-12));
    ASSERT_LE(x, 50e3 * (1 + 1e-12));
    below += x < std::sqrt(5e3 * 50e3);
  }
  EXPECT_NEAR(below / 4000.0, 0.5, 0.03);  // a uniform draw would put 0.27 there
}

TEST(ParameterDraw, IntegerUniformDrawsEveryValueOfItsRangeAndNoOther) {
  const ParameterDraw d = make(DrawKind::kUniform, {2, 5}, 1, true);
  Rng rng(9);
  std::set<double> seen;
  for (int i = 0; i < 400; ++i) seen.insert(d.draw(rng)[0]);
  EXPECT_EQ(seen, (std::set<double>{2, 3, 4, 5}));
}

TEST(ParameterDraw, ChoiceDrawsOnlyAndAllItsOptions) {
  const ParameterDraw d = make(DrawKind::kChoice, {1, 0, 0, 0, 1, 0, 0, 0, 1}, 3);
  Rng rng(10);
  std::set<std::vector<double>> seen;
  for (int i = 0; i < 300; ++i) seen.insert(d.draw(rng));
  EXPECT_EQ(seen, (std::set<std::vector<double>>{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}));
}

TEST(ParameterDraw, UnitVectorsAreUnitAndSpreadOverTheSphere) {
  const ParameterDraw d = make(DrawKind::kUnitVector, {}, 3);
  Rng rng(11);
  Vec3 mean = Vec3::Zero();
  int upper = 0;
  for (int i = 0; i < 4000; ++i) {
    const std::vector<double> x = d.draw(rng);
    ASSERT_NEAR(std::hypot(x[0], x[1], x[2]), 1.0, 1e-12);
    mean += Vec3(x[0], x[1], x[2]) / 4000.0;
    upper += x[2] > 0.5;  // a cap of height 1/2: a quarter of the sphere's area
  }
  EXPECT_LT(mean.norm(), 0.05);
  EXPECT_NEAR(upper / 4000.0, 0.25, 0.03);
}

struct Inner {
  double stiffness = 1.0;
  Vec3 direction{0, 0, 1};
  int cells = 3;
  void visit_fields(ConfigVisitor& v) {
    v.quantity("stiffness", stiffness, Dimension::kPressure, Bounds::positive(), {"-"});
    v.vector3("direction", direction, Dimension::kDimensionless, {"-"});
    v.integer("cells", cells, Bounds::at_least(1), {"-"});
  }
};
struct Outer {
  Inner a, b;
  void visit_fields(ConfigVisitor& v) {
    visit_section(v, "a", a, {"-"});
    visit_section(v, "b", b, {"-"});
  }
};

std::vector<DrawnValue> apply(Outer& o, const ParameterDraws& draws, std::uint64_t seed) {
  return apply_parameter_draws([&](ConfigVisitor& v) { o.visit_fields(v); }, draws, seed);
}

TEST(ParameterDraw, SetsTheDrawnKeysByPathAndReportsTheirValues) {
  ParameterDraws draws;
  draws["b.stiffness"] = make(DrawKind::kUniform, {10, 20});
  draws["a.direction"] = make(DrawKind::kUnitVector, {}, 3);
  draws["b.cells"] = make(DrawKind::kChoice, {4, 6}, 1, true);
  Outer o;
  const std::vector<DrawnValue> v = apply(o, draws, 99);
  EXPECT_EQ(o.a.stiffness, 1.0);  // not drawn: untouched
  EXPECT_GE(o.b.stiffness, 10.0);
  EXPECT_LT(o.b.stiffness, 20.0);
  EXPECT_NEAR(o.a.direction.norm(), 1.0, 1e-12);
  EXPECT_TRUE(o.b.cells == 4 || o.b.cells == 6);
  ASSERT_EQ(v.size(), 5u);  // visiting order; a vector gives three rows
  EXPECT_EQ(v[0].key, "a.direction[0]");
  EXPECT_EQ(v[2].key, "a.direction[2]");
  EXPECT_EQ(v[2].value, o.a.direction.z());
  EXPECT_EQ(v[3].key, "b.stiffness");
  EXPECT_EQ(v[3].value, o.b.stiffness);
  EXPECT_EQ(v[4].key, "b.cells");
}

TEST(ParameterDraw, AKeysValueDependsOnlyOnTheTrialSeedAndTheKey) {
  ParameterDraws one, two;
  one["b.stiffness"] = make(DrawKind::kUniform, {10, 20});
  two = one;
  two["a.stiffness"] = make(DrawKind::kUniform, {10, 20});  // another key drawn beside it
  Outer x, y, z;
  apply(x, one, 5);
  apply(y, two, 5);
  apply(z, one, 6);
  EXPECT_EQ(x.b.stiffness, y.b.stiffness);  // adding a key shifts nothing
  EXPECT_NE(y.a.stiffness, y.b.stiffness);  // two keys, two streams
  EXPECT_NE(x.b.stiffness, z.b.stiffness);  // another trial, another value
}

}  // namespace
}  // namespace needlesteer
