#include <gtest/gtest.h>

#include "sim/verification_insertion.hpp"

namespace needlesteer {

TEST(InsertionVerification, EveryRowPasses) {
  const VerificationTable table = verify_insertion();
  ASSERT_EQ(table.size(), 15u);
  for (const auto& row : table) EXPECT_TRUE(row.pass()) << row.name << ": reference " << row.reference
                                                        << " computed " << row.computed;
}

}  // namespace needlesteer
