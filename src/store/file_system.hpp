#pragma once
#include "core/layers.hpp"
// Which file system holds a results database: SQLite on a network file system is not supported
// (its POSIX locks are unreliable there and WAL's shared-memory index does not work across
// machines, so two machines writing one file corrupt it; sqlite.org/wal.html, "WAL does not work
// over a network filesystem"). Across machines, shards into local databases + `needlesteer
// merge` is the way. Linux tells the file system type (statfs f_type); elsewhere nothing is
// detected.
#include <filesystem>
#include <optional>
#include <string>

namespace needlesteer::store {

struct FileSystemKind {
  std::string name;      // "nfs", "smb", "cifs", "fuse", ...
  bool network = false;  // a network file system for sure; false for FUSE, which may be either
};

/// The kind of a statfs f_type value, nullopt for a local (or unknown) file system.
std::optional<FileSystemKind> remote_file_system_kind(unsigned long long f_type);

/// The network or FUSE file system holding `path` (its nearest existing parent folder when it
/// does not exist yet), or nullopt when local or unknown. A test seam: the environment variable
/// NEEDLESTEER_TEST_FS_TYPE (an f_type in hex, e.g. 0x6969) stands for what statfs says.
std::optional<FileSystemKind> remote_file_system(const std::filesystem::path& path);

}  // namespace needlesteer::store
