#pragma once
// The tests' helper namespaces see every layer, as the command line does (src/core/layers.hpp).
#include "core/layers.hpp"

namespace needlesteer::test {
using namespace needlesteer::cli;
}
namespace needlesteer::testing {
using namespace needlesteer::cli;
}
