// End-to-end: `needlesteer verify` exits 0 when every case passes and 1 when one fails. The
// failure is made with the command's hidden test seam --scale-reference 'TEXT=FACTOR' (scales
// the references of the cases whose name contains TEXT, marks them in the table), here the
// gravity column's u_top = rho g L^2 / 2E by 1.01: as an E or a density 1% off would move it.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include "cli/exit_codes.hpp"
#include "cli_run.hpp"

namespace needlesteer::cli {
namespace {

using testing::CliScratch;
using testing::run_cli;

TEST(CliVerify, PassingCasesExitZero) {
  CliScratch dir("verify_ok");
  const auto r = run_cli("verify --only tissue", dir.path());
  EXPECT_EQ(r.code, exit_code::kOk) << r.out << r.err;
  EXPECT_NE(r.out.find("column under its own weight"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("FAIL"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("ok: 14 of 14 cases pass"), std::string::npos) << r.err;
}

TEST(CliVerify, AFailingCaseExitsOne) {
  CliScratch dir("verify_fail");
  const auto r = run_cli("verify --only tissue --scale-reference 'column under its own weight=1.01'", dir.path());
  EXPECT_EQ(r.code, exit_code::kRuntimeFailure) << r.out << r.err;
  // The two column rows with a non-zero reference (the top displacement, 2 meshes) fail, marked.
  EXPECT_NE(r.out.find("[reference x 1.01] | "), std::string::npos) << r.out;
  std::size_t fails = 0;
  for (auto at = r.out.find("| FAIL"); at != std::string::npos; at = r.out.find("| FAIL", at + 1)) ++fails;
  EXPECT_EQ(fails, 2u) << r.out;
  EXPECT_NE(r.err.find("scaled the reference of 2 case(s) by 1.01"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("FAILED: 12 of 14 cases pass"), std::string::npos) << r.err;
}

TEST(CliVerify, AScaleThatMatchesNoCaseIsAUsageError) {
  CliScratch dir("verify_nomatch");
  EXPECT_EQ(run_cli("verify --only tissue --scale-reference 'no such case=1.01'", dir.path()).code, exit_code::kUsage);
  EXPECT_EQ(run_cli("verify --only tissue --scale-reference 'column=x'", dir.path()).code, exit_code::kUsage);
  // Rows against 0 cannot be scaled: matching only those is no perturbation.
  EXPECT_EQ(run_cli("verify --only tissue --scale-reference 'patch test=2'", dir.path()).code, exit_code::kUsage);
}

// The convergence group runs ten insertions (minutes): only its name is checked here, with a
// --scale-reference that is refused before any group runs (its rows: tests/study/verification_convergence_test.cpp).
TEST(CliVerify, ConvergenceIsAGroup) {
  CliScratch dir("verify_groups");
  const auto help = run_cli("verify --help", dir.path());
  EXPECT_EQ(help.code, exit_code::kOk);
  EXPECT_NE(help.out.find("{tissue,beam,coupling,insertion,robot,convergence}"), std::string::npos) << help.out;
  const auto r = run_cli("verify --only convergence --scale-reference 'convergence=x'", dir.path());
  EXPECT_EQ(r.code, exit_code::kUsage);
  EXPECT_NE(r.err.find("FACTOR must be a finite number"), std::string::npos) << r.err;  // --only was accepted
  const auto bad = run_cli("verify --only convergenc", dir.path());
  EXPECT_EQ(bad.code, exit_code::kUsage);
  EXPECT_NE(bad.err.find("convergenc not in"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace needlesteer::cli
