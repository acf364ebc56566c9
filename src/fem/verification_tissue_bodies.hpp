#pragma once
#include "core/layers.hpp"
// Verification of a tissue model with several bodies (fem/tissue_model.hpp): two disjoint bodies
// in one model move exactly as each simulated alone (implicit Euler steps under gravity, each
// with its own material and Rayleigh damping; and the static sag), and each body's Young's
// modulus is its own (uniaxial tension of two bars in one model). Rows of `needlesteer verify
// --only tissue`.
#include "core/verification.hpp"

namespace needlesteer::fem {

void add_tissue_bodies_rows(VerificationTable& table);

}  // namespace needlesteer::fem
