#pragma once
// One function per subcommand; each lives in its own cmd_<name>.cpp and registers itself on the
// app. The callbacks return their exit code through `result`.
#include <CLI/CLI.hpp>

namespace needlesteer::cli {

void register_study(CLI::App& app, int& result);     // cmd_study.cpp
void register_validate(CLI::App& app, int& result);  // cmd_validate.cpp
void register_results(CLI::App& app, int& result);   // cmd_results.cpp
void register_merge(CLI::App& app, int& result);     // cmd_merge.cpp
void register_verify(CLI::App& app, int& result);    // cmd_verify.cpp
void register_figures(CLI::App& app, int& result);   // cmd_figures.cpp
void register_render(CLI::App& app, int& result);    // cmd_render.cpp

}  // namespace needlesteer::cli
