// Every robot verification row passes, and the table covers FK, Jacobian, IK and latency.
#include "robot/verification.hpp"

#include <gtest/gtest.h>

namespace needlesteer {
namespace {

TEST(RobotVerification, AllRowsPass) {
  const VerificationTable t = verify_robot();
  ASSERT_GE(t.size(), 10u);
  int non_zero_references = 0;
  for (const auto& row : t) {
    EXPECT_TRUE(row.pass()) << row.name << ": reference " << row.reference << ", computed " << row.computed;
    non_zero_references += row.reference != 0.0;
  }
  EXPECT_GE(non_zero_references, 6);  // hand-derived values, not only zero residuals
}

}  // namespace
}  // namespace needlesteer
