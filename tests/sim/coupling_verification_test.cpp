#include <gtest/gtest.h>

#include "sim/verification_coupling.hpp"

namespace needlesteer {

TEST(CouplingVerification, EveryRowPasses) {
  const VerificationTable table = verify_coupling();
  ASSERT_GE(table.size(), 8u);
  for (const auto& row : table) EXPECT_TRUE(row.pass()) << row.name << ": reference " << row.reference
                                                        << " computed " << row.computed;
}

}  // namespace needlesteer
