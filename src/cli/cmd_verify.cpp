// needlesteer verify: runs the analytic verification cases of the physics (tissue FEM, needle
// beam, needle-tissue coupling, robot) and prints case | reference | computed | rel. error |
// tolerance | pass. Exit code 1 when a case fails.
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "fem/verification_beam.hpp"
#include "fem/verification_tissue.hpp"
#include "robot/verification.hpp"
#include "sim/verification_coupling.hpp"
#include "sim/verification_insertion.hpp"

namespace {

struct VerifyArgs {
  std::string only;  // tissue | beam | coupling | robot (empty: all)
};

void print_table(const std::string& group, const needlesteer::VerificationTable& table, int& failed) {
  for (const auto& row : table) {
    const bool ok = row.pass();
    if (!ok) ++failed;
    std::printf("%-9s | %-78s | %13.6g | %13.6g | %9.2e | %8.1e | %s\n", group.c_str(), row.name.c_str(),
                row.reference, row.computed, row.relative_error(), row.tolerance, ok ? "pass" : "FAIL");
  }
}

const needlesteer::cli::Registrar kRegister{"verify", 60, [](CLI::App& app, int& result) {
  auto args = std::make_shared<VerifyArgs>();
  auto* cmd = app.add_subcommand("verify", "Run the physics verification cases against analytic references");
  cmd->add_option("--only", args->only, "run one group only")->check(CLI::IsMember({"tissue", "beam", "coupling", "insertion", "robot"}));
  cmd->callback([args, &result] {
    using Group = std::pair<std::string, std::function<needlesteer::VerificationTable()>>;
    const std::vector<Group> groups = {{"tissue", needlesteer::verify_tissue},
                                       {"beam", needlesteer::verify_beam},
                                       {"coupling", needlesteer::verify_coupling},
                                       {"insertion", needlesteer::verify_insertion},
                                       {"robot", needlesteer::verify_robot}};
    std::printf("%-9s | %-78s | %13s | %13s | %9s | %8s | %s\n", "group", "case", "reference", "computed",
                "rel. err", "tol.", "pass");
    int failed = 0, total = 0;
    for (const auto& [name, run] : groups) {
      if (!args->only.empty() && args->only != name) continue;
      const auto table = run();
      total += static_cast<int>(table.size());
      print_table(name, table, failed);
      std::fflush(stdout);
    }
    std::cerr << (failed == 0 ? "ok: " : "FAILED: ") << total - failed << " of " << total << " cases pass\n";
    result = failed == 0 ? needlesteer::exit_code::kOk : needlesteer::exit_code::kRuntimeFailure;
  });
}};

}  // namespace
