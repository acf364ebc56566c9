// needlesteer merge OUT.sqlite SHARD.sqlite...: combine the shard databases of one study
// (`study --shard I/N` runs) into one, identical to what a single run would have stored.
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "store/merge.hpp"

namespace {

using namespace needlesteer;
using namespace needlesteer::cli;  // and through it every layer (core/layers.hpp)

struct MergeArgs {
  std::string out;
  std::vector<std::string> shards;
};

const cli::Registrar kRegister{
    "merge", 50, [](CLI::App& app, int& result) {
      auto args = std::make_shared<MergeArgs>();
      auto* cmd = app.add_subcommand("merge", "Combine shard databases of one study into one database");
      cmd->add_option("out", args->out, "merged database to create (must not exist)")->required();
      cmd->add_option("shards", args->shards, "shard databases (from `study --shard I/N`)")->required();
      cmd->callback([args, &result] {
        const std::vector<std::filesystem::path> shards(args->shards.begin(), args->shards.end());
        const MergeReport r = merge_databases(args->out, shards);
        std::cerr << "merged " << r.shards << " shard(s) into " << args->out << ": " << r.trials << " of "
                  << r.expected_trials << " trials\n";
        if (r.trials < r.expected_trials)
          std::cerr << "note: " << r.expected_trials - r.trials
                    << " trial(s) missing; run `needlesteer study` on the merged database to complete it\n";
        result = exit_code::kOk;
      });
    }};

}  // namespace
