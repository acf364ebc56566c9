#pragma once
#include "core/layers.hpp"
// Verification cases of the constraint solver and the coupling operators (issue 3,
// "Constraint solver"): PGS against a dense KKT solve of eq. 1, friction bounds, an analytic
// stick/slip case, and symmetry / positive semi-definiteness of the Delassus operator W.
// Run by `needlesteer verify` and by tests/sim/coupling_verification_test.cpp.
#include "core/verification.hpp"

namespace needlesteer::sim {

VerificationTable verify_coupling();

}  // namespace needlesteer::sim
