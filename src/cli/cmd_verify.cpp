// needlesteer verify: runs the analytic verification cases of the physics (tissue FEM, needle
// beam, needle-tissue coupling, insertion, robot) and the mesh convergence of the gel insertion,
// and prints case | reference | computed | rel. error | tolerance | pass. Exit code 1 when a
// case fails. The convergence group runs ten insertions (studies/convergence_gel.yaml, compiled
// in; study/verification_convergence.hpp): minutes (417 s on 2 shared cores,
// docs/results/2026-12-22-mesh-convergence.md), where the others take seconds.
//
// Test seam (hidden from --help, documented in docs/cli.md#commands): --scale-reference 'TEXT=FACTOR'
// multiplies the reference of every case whose name contains TEXT by FACTOR, as a wrong
// reference (or a model off by that factor) would, so that a test can show that a failing case
// makes the command fail (tests/cli/cli_verify_test.cpp). Nothing is changed silently: each
// scaled case is marked "[reference x FACTOR]" in the table and stderr says how many were
// scaled; no matching case with a non-zero reference is a usage error (exit 2).
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "fem/verification_beam.hpp"
#include "fem/verification_tissue.hpp"
#include "robot/verification.hpp"
#include "sim/verification_coupling.hpp"
#include "sim/verification_insertion.hpp"
#include "study/verification_convergence.hpp"

namespace {

struct VerifyArgs {
  std::string only;   // one of verify_groups() (empty: all)
  std::string scale;  // test seam: "TEXT=FACTOR" (empty: none)
};

struct ReferenceScale {
  std::string text;
  double factor = 1.0;
  int scaled = 0;  // cases scaled so far (non-zero references only)
};

ReferenceScale parse_scale(const std::string& spec) {
  const auto eq = spec.rfind('=');
  ReferenceScale s;
  if (eq == std::string::npos || eq == 0) throw CLI::ValidationError("--scale-reference", "expected TEXT=FACTOR");
  s.text = spec.substr(0, eq);
  std::size_t used = 0;
  try {
    s.factor = std::stod(spec.substr(eq + 1), &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != spec.size() - eq - 1 || !std::isfinite(s.factor))
    throw CLI::ValidationError("--scale-reference", "FACTOR must be a finite number");
  return s;
}

void apply_scale(needlesteer::VerificationTable& table, ReferenceScale& s) {
  for (auto& row : table) {
    if (row.reference == 0 || row.name.find(s.text) == std::string::npos) continue;
    row.reference *= s.factor;
    char factor[32];
    std::snprintf(factor, sizeof factor, "%.17g", s.factor);
    row.name += " [reference x ";
    row.name += factor;
    row.name += ']';
    ++s.scaled;
  }
}

using Group = std::pair<std::string, std::function<needlesteer::VerificationTable()>>;

// The groups, in the order they run: --only takes their names.
const std::vector<Group>& verify_groups() {
  static const std::vector<Group> k = {{"tissue", needlesteer::fem::verify_tissue},
                                       {"beam", needlesteer::fem::verify_beam},
                                       {"coupling", needlesteer::sim::verify_coupling},
                                       {"insertion", [] { return needlesteer::sim::verify_insertion(); }},
                                       {"robot", needlesteer::robot::verify_robot},
                                       {"convergence", needlesteer::study::verify_convergence}};
  return k;
}

void print_table(const std::string& group, const needlesteer::VerificationTable& table, int& failed) {
  for (const auto& row : table) {
    const bool ok = row.pass();
    if (!ok) ++failed;
    std::printf("%-11s | %-78s | %13.6g | %13.6g | %9.2e | %8.1e | %s\n", group.c_str(), row.name.c_str(),
                row.reference, row.computed, row.relative_error(), row.tolerance, ok ? "pass" : "FAIL");
  }
}

const needlesteer::cli::Registrar kRegister{
    "verify", 60, [](CLI::App& app, int& result) {
      auto args = std::make_shared<VerifyArgs>();
      auto* cmd = app.add_subcommand("verify", "Run the physics verification cases against analytic references");
      std::vector<std::string> names;
      for (const auto& g : verify_groups()) names.push_back(g.first);
      cmd->add_option("--only", args->only, "run one group only (convergence: minutes)")->check(CLI::IsMember(names));
      cmd->add_option("--scale-reference", args->scale, "test seam: scale the matching cases' references")->group("");
      cmd->callback([args, &result] {
        std::optional<ReferenceScale> scale;
        if (!args->scale.empty()) scale = parse_scale(args->scale);
        std::printf("%-11s | %-78s | %13s | %13s | %9s | %8s | %s\n", "group", "case", "reference", "computed",
                    "rel. err", "tol.", "pass");
        int failed = 0, total = 0;
        for (const auto& [name, run] : verify_groups()) {
          if (!args->only.empty() && args->only != name) continue;
          auto table = run();
          if (scale) apply_scale(table, *scale);
          total += static_cast<int>(table.size());
          print_table(name, table, failed);
          std::fflush(stdout);
        }
        if (scale) {
          std::cerr << "verify: --scale-reference scaled the reference of " << scale->scaled << " case(s) by "
                    << scale->factor << "\n";
          if (scale->scaled == 0)
            throw CLI::ValidationError("--scale-reference",
                                       "no case with a non-zero reference contains '" + scale->text + "'");
        }
        std::cerr << (failed == 0 ? "ok: " : "FAILED: ") << total - failed << " of " << total << " cases pass\n";
        result = failed == 0 ? needlesteer::exit_code::kOk : needlesteer::exit_code::kRuntimeFailure;
      });
    }};

}  // namespace
