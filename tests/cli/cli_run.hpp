#pragma once
#include "test_namespaces.hpp"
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

#include "scratch_dir.hpp"

namespace needlesteer::testing {

/// Concatenation by append (GCC 12 warns falsely, -Wrestrict, on chains of string operator+).
inline std::string cat(std::initializer_list<std::string_view> parts) {
  std::string out;
  for (std::string_view p : parts) out.append(p);
  return out;
}

struct CliResult {
  int code = -1;    // exit status (-1: killed by a signal)
  std::string out;  // stdout
  std::string err;  // stderr
};

/// Runs `NEEDLESTEER_EXE <args>` through the shell (args are shell words, quote as needed).
inline CliResult run_cli(const std::string& args, const std::filesystem::path& scratch, bool in_scratch = false) {
  const auto out_file = scratch / "cli.stdout";
  const auto err_file = scratch / "cli.stderr";
  const std::string cmd = (in_scratch ? "cd '" + scratch.string() + "' && " : std::string()) + "'" + NEEDLESTEER_EXE +
                          "' " + args + " >'" + out_file.string() + "' 2>'" + err_file.string() + "'";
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

/// A fresh scratch directory for a CLI test, removed with the object.
struct CliScratch : ScratchDir {
  explicit CliScratch(const std::string& tag) : ScratchDir("cli_" + tag) {}
};

}  // namespace needlesteer::testing
