#pragma once
// Runs the real needlesteer executable (NEEDLESTEER_EXE) as a subprocess for end-to-end tests.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <string_view>

namespace needlesteer::testing {

/// Concatenation by append (GCC 12 warns falsely, -Wrestrict, on chains of string operator+).
inline std::string cat(std::initializer_list<std::string_view> parts) {
  std::string out;
  for (std::string_view p : parts) out.append(p);
  return out;
}

struct CliResult {
  int code = -1;       // exit status (-1: killed by a signal)
  std::string out;     // stdout
  std::string err;     // stderr
};

/// Runs `NEEDLESTEER_EXE <args>` through the shell (args are shell words, quote as needed).
inline CliResult run_cli(const std::string& args, const std::filesystem::path& scratch, bool in_scratch = false) {
  const auto out_file = scratch / "cli.stdout";
  const auto err_file = scratch / "cli.stderr";
  const std::string cmd = (in_scratch ? "cd '" + scratch.string() + "' && " : std::string()) + "'" + NEEDLESTEER_EXE + "' " + args + " >'" + out_file.string() + "' 2>'" +
                          err_file.string() + "'";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  const auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  r.out = slurp(out_file);
  r.err = slurp(err_file);
  return r;
}

/// A fresh scratch directory, removed with the object.
class CliScratch {
 public:
  explicit CliScratch(const std::string& tag) {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("needlesteer_cli_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~CliScratch() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& n) const { return path_ / n; }

 private:
  std::filesystem::path path_;
};

}  // namespace needlesteer::testing
