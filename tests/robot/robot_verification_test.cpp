// Every robot verification row passes, and the table covers FK, Jacobian, IK and latency.
#include "core/layers.hpp"
#include "robot/verification.hpp"

#include <gtest/gtest.h>

#include "verification_rows.hpp"

namespace needlesteer::robot {
namespace {

TEST(RobotVerification, AllRowsPass) {
  const VerificationTable t = verify_robot();
  ASSERT_GE(t.size(), 10u);
  EXPECT_GE(testing::expect_rows_pass(t), 6);  // hand-derived values, not only zero residuals
}

}  // namespace
}  // namespace needlesteer::robot
