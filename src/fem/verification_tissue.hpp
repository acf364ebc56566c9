#pragma once
#include "core/layers.hpp"
// Tissue FEM verification cases for `needlesteer verify` and the ctest label "verification":
// rigid-motion invariance of the elastic force, uniaxial tension (E and nu recovered), the
// constant-strain patch test, convergence of a clamped block under gravity with refinement,
// a finite-difference check of K against f, and several bodies in one model
// (fem/verification_tissue_bodies.hpp).
#include "core/verification.hpp"

namespace needlesteer::fem {

VerificationTable verify_tissue();

}  // namespace needlesteer::fem
