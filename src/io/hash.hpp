#pragma once
#include "core/layers.hpp"
// Content hash of bytes (a resolved study, a model file's payload): equal bytes, equal hashes,
// on every platform.
#include <cstdint>
#include <string>
#include <string_view>

namespace needlesteer::io {

/// FNV-1a, 64 bits.
std::uint64_t fnv1a64(std::string_view bytes);

/// fnv1a64 as 16 lower-case hex digits.
std::string content_hash_hex(std::string_view bytes);

}  // namespace needlesteer::io
