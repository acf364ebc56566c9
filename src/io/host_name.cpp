#include "io/host_name.hpp"
#include "core/layers.hpp"

#include <unistd.h>

namespace needlesteer::io {

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

}  // namespace needlesteer::io
