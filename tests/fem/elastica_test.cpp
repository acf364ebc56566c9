// The elastica reference against published values and the small-load limit.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include "core/error.hpp"
#include "fem/elastica.hpp"

namespace needlesteer::fem {
namespace {

TEST(Elastica, MatchesBisshoppDrucker) {
  // Bisshopp & Drucker (1945), PL^2/EI = 1: vertical 0.30172 L, horizontal shortening 0.05643 L.
  const ElasticaTip t = elastica_cantilever_tip(1.0);
  EXPECT_NEAR(t.deflection, 0.30172, 1e-5);
  EXPECT_NEAR(1.0 - t.axial, 0.05643, 1e-5);
}

TEST(Elastica, SmallLoadIsLinearTheory) {
  const double alpha = 1e-4;
  const ElasticaTip t = elastica_cantilever_tip(alpha);
  EXPECT_NEAR(t.deflection, alpha / 3, 1e-6 * alpha);
  EXPECT_NEAR(t.tip_angle, alpha / 2, 1e-6 * alpha);
  EXPECT_NEAR(t.root_curvature, alpha, 1e-6 * alpha);
}

TEST(Elastica, ConvergesWithSteps) {
  const ElasticaTip a = elastica_cantilever_tip(10.0, 500), b = elastica_cantilever_tip(10.0, 4000);
  EXPECT_NEAR(a.deflection, b.deflection, 1e-9);
  EXPECT_GT(b.deflection, 0.8);  // large deflection indeed
  EXPECT_LT(b.tip_angle, 1.5707963);
}

TEST(Elastica, RejectsOutOfRangeLoad) {
  EXPECT_THROW(elastica_cantilever_tip(0.0), InputError);
  EXPECT_THROW(elastica_cantilever_tip(25.0), InputError);
}

}  // namespace
}  // namespace needlesteer::fem
