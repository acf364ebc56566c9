#pragma once
#include "core/layers.hpp"
// Subcommand registry. Each subcommand lives in its own cmd_<name>.cpp and registers itself
// with a file-scope registrar (the CLI sources are linked straight into the executable, so
// every registrar runs):
//
//   static const needlesteer::cli::Registrar kRegister{"results", 30,
//       [](CLI::App& app, int& result) { auto* cmd = app.add_subcommand("results", "..."); ... }};
//
// `order` sorts the subcommands in --help. A callback reports its exit code through `result`
// (exceptions: InputError -> exit 3, anything else -> exit 1; see exit_codes.hpp).
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace needlesteer::cli {

using RegisterFn = std::function<void(CLI::App& app, int& result)>;

struct Registration {
  std::string name;
  int order;
  RegisterFn fn;
};

std::vector<Registration>& registry();

struct Registrar {
  Registrar(std::string name, int order, RegisterFn fn) {
    registry().push_back({std::move(name), order, std::move(fn)});
  }
};

}  // namespace needlesteer::cli
