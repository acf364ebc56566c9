#include <gtest/gtest.h>
#include "core/layers.hpp"

#include "sim/verification_insertion.hpp"
#include "verification_rows.hpp"

namespace needlesteer::sim {

class InsertionVerification : public ::testing::TestWithParam<FreeMotion> {};

// Both free-motion schemes (simulation.free_motion): the exact PCG and the factorized step.
TEST_P(InsertionVerification, EveryRowPasses) {
  const VerificationTable table = verify_insertion(GetParam());
  ASSERT_EQ(table.size(), 15u);
  testing::expect_rows_pass(table);
}

INSTANTIATE_TEST_SUITE_P(FreeMotion, InsertionVerification,
                         ::testing::Values(FreeMotion::kPcg, FreeMotion::kFactorized));

}  // namespace needlesteer::sim
