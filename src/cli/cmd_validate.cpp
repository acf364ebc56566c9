// needlesteer validate FILE.yaml [--set k=v ...] [--trials N]: parse and check a study, build
// what `study` builds before its first trial (each variant's mesh, FE model, learned model), and
// print the resolved study (every default filled in, SI values) as YAML on stdout.
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "control/insertion_trial.hpp"
#include "study/runner.hpp"
#include "study/study.hpp"

namespace {

struct ValidateArgs {
  std::string file;
  std::vector<std::string> set;
  int trials = 0;
};

const needlesteer::cli::Registrar kRegister{
    "validate", 20, [](CLI::App& app, int& result) {
      auto args = std::make_shared<ValidateArgs>();
      auto* cmd = app.add_subcommand("validate", "Check a study file and print the resolved study as YAML");
      cmd->add_option("file", args->file, "study file (.yaml)")->required();
      cmd->add_option("--set", args->set,
                      "override a key: key.path=value (repeatable; variants.<name>.key=value for one variant)");
      auto* trials = cmd->add_option("--trials", args->trials, "trials per variant (overrides study.trials)");
      cmd->callback([args, trials, &result] {
        needlesteer::study::StudyOverrides o;
        o.set = args->set;
        if (trials->count() > 0) o.trials = args->trials;
        const needlesteer::study::Study s = needlesteer::study::load_study(args->file, o);
        // A Gmsh file that does not load, a tag the study names that the mesh lacks, a bad model
        // file: the errors `study` would stop at, before it touches a database.
        const std::string base_dir = std::filesystem::path(args->file).parent_path().string();
        needlesteer::study::build_programs(s, [&](const needlesteer::study::VariantSpec& v) {
          return needlesteer::control::make_trial_program(v.config, base_dir);
        });
        std::cout << "# resolved study from " << s.source_path << " (content hash " << s.content_hash << ", "
                  << s.variants.size() << " variant(s) x " << s.trials << " trials)\n"
                  << s.inheritance_comment() << s.resolved_yaml;
        std::cerr << "ok: " << s.source_path << " is a valid study\n";
        result = needlesteer::exit_code::kOk;
      });
    }};

}  // namespace
