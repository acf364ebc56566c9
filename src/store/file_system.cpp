#include "store/file_system.hpp"
#include "core/layers.hpp"

#include <sys/vfs.h>

#include <cstdlib>
#include <string_view>

namespace needlesteer::store {

std::optional<FileSystemKind> remote_file_system_kind(unsigned long long f_type) {
  // Magic numbers from linux/magic.h and the file systems' sources.
  struct Known {
    unsigned long long magic;
    const char* name;
    bool network;
  };
  static constexpr Known kKnown[] = {
      {0x6969, "nfs", true},          {0x517B, "smb", true},        {0xFF534D42, "cifs", true},
      {0xFE534D42, "smb2", true},     {0x5346414F, "afs", true},    {0x6B414653, "kafs", true},
      {0x00C36400, "ceph", true},     {0x0BD00BD0, "lustre", true}, {0x47504653, "gpfs", true},
      {0x01021997, "9p", true},       {0x73757245, "coda", true},   {0x564C, "ncp", true},
      {0x20030528, "orangefs", true}, {0x19830326, "beegfs", true}, {0x65735546, "fuse", false},
  };
  for (const Known& k : kKnown)
    if (k.magic == f_type) return FileSystemKind{k.name, k.network};
  return std::nullopt;
}

std::optional<FileSystemKind> remote_file_system(const std::filesystem::path& path) {
  if (const char* fake = std::getenv("NEEDLESTEER_TEST_FS_TYPE"); fake && *fake)
    return remote_file_system_kind(std::strtoull(fake, nullptr, 16));
  std::filesystem::path p = std::filesystem::absolute(path);
  std::error_code ec;
  while (!std::filesystem::exists(p, ec) && p.has_parent_path() && p.parent_path() != p) p = p.parent_path();
  struct statfs fs {};
  if (statfs(p.c_str(), &fs) != 0) return std::nullopt;
  return remote_file_system_kind(static_cast<unsigned long long>(fs.f_type));
}

}  // namespace needlesteer::store
