// needlesteer: the command-line front end. Data goes to stdout, messages and progress to stderr.
#include <algorithm>
#include <csignal>
#include <iostream>
#include "core/layers.hpp"

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "core/error.hpp"
#include "needlesteer/version.hpp"

namespace needlesteer::cli {
std::vector<Registration>& registry() {
  static std::vector<Registration> r;
  return r;
}
}  // namespace needlesteer::cli

int main(int argc, char** argv) {
  using namespace needlesteer;
  // Over a file-size limit (ulimit -f, like a full disk) write() would raise SIGXFSZ and kill
  // the process without a word; ignored, the write fails with EFBIG, SQLite reports it and the
  // command ends with its error message (exit 1). Finished trials stay committed either way.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"needlesteer: robotic flexible-needle steering in deformable, moving tissue"};
  app.set_version_flag("--version", std::string("needlesteer ") + kVersion + " (git " + kGitRevision + ")");
  app.require_subcommand(1);
  int result = exit_code::kOk;
  auto& commands = cli::registry();
  std::stable_sort(commands.begin(), commands.end(), [](const auto& a, const auto& b) { return a.order < b.order; });
  for (const auto& c : commands) c.fn(app, result);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? exit_code::kOk : exit_code::kUsage;
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_code::kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_code::kRuntimeFailure;
  }
  return result;
}
