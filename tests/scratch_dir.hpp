#pragma once
#include "test_namespaces.hpp"
// A scratch directory for the tests that write files (databases, CLI outputs).
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace needlesteer::testing {

/// A fresh, empty directory under the system temp dir, removed with the object; `tag` and the
/// process id keep parallel test processes apart.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag) {
    path_ = std::filesystem::temp_directory_path() /
            ("needlesteer_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter()++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  static int& counter() {
    static int c = 0;
    return c;
  }
  std::filesystem::path path_;
};

}  // namespace needlesteer::testing
