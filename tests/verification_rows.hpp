#pragma once
#include "test_namespaces.hpp"
// The check every *_verification_test makes of its layer's table: each row passes and computed
// something, and is printed so that a run's log holds the numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/verification.hpp"

namespace needlesteer::testing {

/// Expects every row of `table` to pass and to be non-trivial: a finite value, non-zero against
/// a non-zero reference (rows against zero are residuals whose scale the producer checks).
/// Returns how many rows have a non-zero reference.
inline int expect_rows_pass(const VerificationTable& table) {
  int non_zero_references = 0;
  for (const VerificationRow& row : table) {
    SCOPED_TRACE(row.name);
    std::printf("ROW %-100s ref %-14.9g got %-14.9g err %.3e (tol %.1e)\n", row.name.c_str(), row.reference,
                row.computed, row.relative_error(), row.tolerance);
    EXPECT_TRUE(row.pass()) << "reference " << row.reference << ", computed " << row.computed << ", relative error "
                            << row.relative_error() << " > " << row.tolerance;
    EXPECT_TRUE(std::isfinite(row.computed));
    if (row.reference != 0) {
      EXPECT_NE(row.computed, 0.0);
      ++non_zero_references;
    }
  }
  return non_zero_references;
}

}  // namespace needlesteer::testing
