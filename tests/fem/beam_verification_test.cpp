// Every beam verification row (fem/verification_beam.hpp) passes, and checks something.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fem/verification_beam.hpp"

namespace needlesteer {
namespace {

TEST(BeamVerification, AllRowsPass) {
  const VerificationTable table = verify_beam();
  ASSERT_GE(table.size(), 20u);
  for (const VerificationRow& row : table) {
    SCOPED_TRACE(row.name);
    EXPECT_TRUE(row.pass()) << "reference " << row.reference << " computed " << row.computed << " rel. error "
                            << row.relative_error() << " tolerance " << row.tolerance;
    // Non-trivial: analytic rows have a non-zero reference; error rows (reference 0) are
    // normalized by a non-zero scale inside verify_beam, so a NaN or a zero scale fails here.
    EXPECT_TRUE(std::isfinite(row.computed));
    if (row.reference != 0) {
      EXPECT_GT(std::abs(row.computed), 0.0);
    }
    std::printf("%-90s ref %-12.6g got %-12.6g err %.2e (tol %.0e)\n", row.name.c_str(), row.reference, row.computed,
                row.relative_error(), row.tolerance);
  }
}

}  // namespace
}  // namespace needlesteer
