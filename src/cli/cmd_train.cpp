// needlesteer train FILE.yaml [--set key.path=value ...] [--threads N] [--quiet] [--import MODULE.pt]
//                             [--guard-for MODEL.nsmodel]
// needlesteer train --reference
// Trains the learned inverse model on a study's samples (schema/train.md), writes the model file
// and the training_run row; --import brings a TorchScript module's weights in instead;
// --guard-for fits the out-of-distribution guard of an existing model on the file's data and
// split and writes it into that model (same weights), without training.
// SIGINT/SIGTERM: the best model so far is written, the run stored 'interrupted', exit 130.
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "learn/provenance.hpp"
#include "learn/training_loader.hpp"
#include "learn/training_reference.hpp"
#include "learn/training_run.hpp"
#include "study/signals.hpp"

namespace {

using namespace needlesteer;
using namespace needlesteer::cli;  // and through it every layer (core/layers.hpp)

struct TrainArgs {
  std::string file, import_module, guard_for;
  std::vector<std::string> set;
  int threads = 0;
  bool quiet = false;
  bool reference = false;
};

int run(const TrainArgs& args, bool threads_given) {
  if (args.reference) {
    std::cout << learn::training_reference_markdown();
    return exit_code::kOk;
  }
  if (args.file.empty()) throw CLI::RequiredError("FILE (the training file)");
  learn::TrainingOverrides overrides;
  overrides.set = args.set;
  if (threads_given) overrides.threads = args.threads;
  const learn::TrainingSpec spec = learn::load_training(args.file, overrides);

  // What the provenance records if /proc is not there: the same command, rebuilt.
  std::string fallback = "needlesteer train " + args.file;
  for (const auto& s : args.set) fallback += " --set '" + s + "'";
  if (threads_given) fallback += " --threads " + std::to_string(args.threads);
  if (!args.import_module.empty()) fallback += " --import " + args.import_module;
  if (!args.guard_for.empty()) fallback += " --guard-for " + args.guard_for;

  StopFlag stop{false};
  StopSignals signals(stop);
  learn::RunOptions options;
  options.log = args.quiet ? nullptr : &std::cerr;
  options.stop = &stop;
  options.command_line = learn::this_command_line(fallback);
  options.import_module = args.import_module;
  if (!args.guard_for.empty()) {
    if (!args.import_module.empty()) throw CLI::ValidationError("--guard-for", "cannot be combined with --import");
    learn::add_guard(spec, args.guard_for, options);
    return exit_code::kOk;
  }
  const learn::RunOutcome outcome = learn::run_training(spec, options);
  return outcome.status == "interrupted" ? exit_code::kInterrupted : exit_code::kOk;
}

const cli::Registrar kRegister{
    "train", 15, [](CLI::App& app, int& result) {
      auto args = std::make_shared<TrainArgs>();
      auto* cmd = app.add_subcommand("train", "Train the learned inverse model on study samples (schema/train.md)");
      cmd->add_option("file", args->file, "training file (.yaml)");
      cmd->add_option("--set", args->set, "override a key: key.path=value (repeatable)");
      auto* threads =
          cmd->add_option("--threads", args->threads, "libtorch threads (overrides train.threads; 0: all cores)")
              ->check(CLI::NonNegativeNumber);
      cmd->add_flag("--quiet", args->quiet, "no progress on stderr");
      cmd->add_option("--import", args->import_module,
                      "evaluate and store a TorchScript module's weights instead of training (schema/model_format.md)");
      cmd->add_option("--guard-for", args->guard_for,
                      "fit the guard (controller.guard) of this existing model file on the training file's data and "
                      "split, and write it into the model; no training");
      cmd->add_flag("--reference", args->reference, "print the training-file reference (schema/train.md) and exit");
      cmd->callback([args, threads, &result] { result = run(*args, threads->count() > 0); });
    }};

}  // namespace
