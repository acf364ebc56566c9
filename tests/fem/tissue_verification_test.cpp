#include <gtest/gtest.h>

#include "fem/verification_tissue.hpp"

namespace needlesteer {
namespace {

TEST(TissueVerification, EveryRowPassesAndIsNonTrivial) {
  const VerificationTable table = verify_tissue();
  ASSERT_EQ(table.size(), 14u);
  for (const VerificationRow& row : table) {
    EXPECT_TRUE(row.pass()) << row.name << ": reference " << row.reference << ", computed " << row.computed
                            << ", relative error " << row.relative_error() << " > " << row.tolerance;
    // Non-trivial: a row against a non-zero reference computed something non-zero; rows
    // against zero are residuals whose scale is checked inside (|f(deformed)| > 0 etc.).
    if (row.reference != 0) {
      EXPECT_NE(row.computed, 0.0) << row.name;
    }
    EXPECT_TRUE(std::isfinite(row.computed)) << row.name;
  }
}

}  // namespace
}  // namespace needlesteer
