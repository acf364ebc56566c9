#include <gtest/gtest.h>
#include "core/layers.hpp"

#include "sim/verification_coupling.hpp"
#include "verification_rows.hpp"

namespace needlesteer::sim {

TEST(CouplingVerification, EveryRowPasses) {
  const VerificationTable table = verify_coupling();
  ASSERT_GE(table.size(), 8u);
  testing::expect_rows_pass(table);
}

}  // namespace needlesteer::sim
