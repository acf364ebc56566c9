#pragma once
// Tissue FEM verification cases for `needlesteer verify` and the ctest label "verification":
// rigid-motion invariance of the elastic force, uniaxial tension (E and nu recovered), the
// constant-strain patch test, convergence of a clamped block under gravity with refinement,
// and a finite-difference check of K against f.
#include "core/verification.hpp"

namespace needlesteer {

VerificationTable verify_tissue();

}  // namespace needlesteer
