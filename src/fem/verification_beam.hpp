#pragma once
#include "core/layers.hpp"
// The needle's verification cases (issue 3), for `needlesteer verify` and the ctest label
// `verification`: cantilever (PL^3/3EI), pure end moment up to a full circle, large tip loads
// against the elastica, rigid-motion invariance, tangent and interpolation Jacobians against
// finite differences. All with the default needle (13 nodes).
#include "core/verification.hpp"

namespace needlesteer::fem {

VerificationTable verify_beam();

}  // namespace needlesteer::fem
