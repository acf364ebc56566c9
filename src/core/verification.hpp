#pragma once
// One row of `needlesteer verify`: an analytic (or independent) reference against the computed
// value. Verification cases live beside the code they check (fem/, sim/, robot/) and are run
// both by `needlesteer verify` and by the ctest label "verification".
#include <cmath>
#include <string>
#include <vector>

namespace needlesteer {

struct VerificationRow {
  std::string name;      // "beam: cantilever tip deflection (PL^3/3EI)"
  double reference = 0;  // analytic / independent value
  double computed = 0;
  double tolerance = 0;  // allowed relative error (or absolute when reference == 0)
  double relative_error() const {
    return reference != 0 ? std::abs(computed - reference) / std::abs(reference) : std::abs(computed);
  }
  bool pass() const { return relative_error() <= tolerance; }
};

using VerificationTable = std::vector<VerificationRow>;

}  // namespace needlesteer
