#pragma once
#include "core/layers.hpp"
// Verification of the insertion model (issue 3, "Straight insertion into the gel"): the needle
// pushed straight along the centre axis of a gel box whose mesh is mirror symmetric about the
// two planes through that axis (mesh split "mirrored", far face clamped), so by symmetry the exact
// answer has no lateral motion at all. Checks the lateral tip deviation, the shaft points created
// every constraint_spacing, the insertion force against the model's own law while the needle
// slides (cutting force + shaft_grip * spacing per shaft point), the entry point's drag and the
// depth against a static solve of the tissue alone under those forces; then the same through a
// skin, a gap and the gel (sim/verification_insertion_bodies.hpp).
// Run by `needlesteer verify` and by tests/sim/insertion_verification_test.cpp.
#include <string>

#include "core/verification.hpp"
#include "sim/sim_config.hpp"

namespace needlesteer::sim {

/// `free_motion`: simulation.free_motion of both set-ups (the tests run "pcg" and "factorized").
VerificationTable verify_insertion(FreeMotion free_motion = FreeMotion::kAuto);

}  // namespace needlesteer::sim
