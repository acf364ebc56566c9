#include <gtest/gtest.h>
#include <cstdio>

#include "sim/verification_insertion.hpp"

namespace needlesteer {

class InsertionVerification : public ::testing::TestWithParam<FreeMotion> {};

// Both free-motion schemes (simulation.free_motion): the exact PCG and the factorized step.
TEST_P(InsertionVerification, EveryRowPasses) {
  const VerificationTable table = verify_insertion(GetParam());
  ASSERT_EQ(table.size(), 15u);
  for (const auto& row : table) std::printf("ROW %-100s %.9g %.9g %.3e %.1e\n", row.name.c_str(), row.reference, row.computed, row.relative_error(), row.tolerance);
  for (const auto& row : table) EXPECT_TRUE(row.pass()) << row.name << ": reference " << row.reference
                                                        << " computed " << row.computed;
}

INSTANTIATE_TEST_SUITE_P(FreeMotion, InsertionVerification, ::testing::Values(FreeMotion::kPcg, FreeMotion::kFactorized));

}  // namespace needlesteer
