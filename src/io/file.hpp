#pragma once
#include "core/layers.hpp"
// Whole-file input and output: a size-capped read of an input file (a study, a training file, a
// model) and an atomic write, each with its errors as InputErrors naming the file.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace needlesteer::io {

/// The cap of read_input_file unless told: far above any study or training file.
inline constexpr std::size_t kMaxInputBytes = 64u << 20;

/// The bytes of a regular file or a pipe (`<(...)`) of at most `max_bytes`: a directory, a device
/// (/dev/zero) or a larger file is refused instead of read as empty or until memory runs out.
/// Throws InputError(file, "cannot read the <what>: ...") or ("the <what> is larger than ...").
std::string read_input_file(const std::filesystem::path& file, std::string_view what,
                            std::size_t max_bytes = kMaxInputBytes);

/// Writes `bytes` to a new temporary file beside `path` (creating its folder), flushes it to disk
/// and renames it over `path`: a reader sees the old file or the new one, never half of one.
/// Throws InputError(where, "cannot write: ...").
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes, const std::string& where);

}  // namespace needlesteer::io
