// Every beam and tissue verification row (fem/verification_beam.hpp, fem/verification_tissue.hpp)
// passes, and checks something: rows against zero are residuals whose scale is checked inside
// (normalized by a non-zero scale, |f(deformed)| > 0 etc.).
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include "fem/verification_beam.hpp"
#include "fem/verification_tissue.hpp"
#include "verification_rows.hpp"

namespace needlesteer::fem {
namespace {

TEST(BeamVerification, AllRowsPass) {
  const VerificationTable table = verify_beam();
  ASSERT_GE(table.size(), 20u);
  testing::expect_rows_pass(table);
}

TEST(TissueVerification, EveryRowPassesAndIsNonTrivial) {
  const VerificationTable table = verify_tissue();
  ASSERT_EQ(table.size(), 14u);
  testing::expect_rows_pass(table);
}

}  // namespace
}  // namespace needlesteer::fem
