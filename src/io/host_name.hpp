#pragma once
#include "core/layers.hpp"
// The machine a run or a trial claim comes from (training_run.host, the claims' owner).
#include <string>

namespace needlesteer::io {

/// This machine's host name (gethostname), "unknown" when it fails.
std::string host_name();

}  // namespace needlesteer::io
