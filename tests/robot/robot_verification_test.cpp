// Every robot verification row passes, and the table covers FK, Jacobian, IK and latency.
#include "robot/verification.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace needlesteer {
namespace {

TEST(RobotVerification, AllRowsPass) {
  const VerificationTable t = verify_robot();
  ASSERT_GE(t.size(), 10u);
  int non_zero_references = 0;
  for (const auto& row : t) {
    std::printf("ROW %-90s %.12g %.12g %.3e %.1e\n", row.name.c_str(), row.reference, row.computed, row.relative_error(), row.tolerance);
    EXPECT_TRUE(row.pass()) << row.name << ": reference " << row.reference << ", computed " << row.computed;
    non_zero_references += row.reference != 0.0;
  }
  EXPECT_GE(non_zero_references, 6);  // hand-derived values, not only zero residuals
}

}  // namespace
}  // namespace needlesteer
