// needlesteer study FILE.yaml [--db PATH] [--threads N] [--trials N] [--shard I/N]
//                  [--variant NAME ...] [--trial I ...] [--set key.path=value ...] [--fresh] [--quiet]
//                  [--allow-network-fs]
// Runs a study into its results database (default results/<study name>.sqlite), resuming what a
// previous run left (see study/runner.hpp for the rules). Progress and the closing table go to
// stderr; SIGINT/SIGTERM stop cleanly with exit code 130 (a second signal exits at once).
// Several processes may run one study on one database on one machine (study/runner.hpp); a
// database on a network file system is refused (store/file_system.hpp).
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "control/insertion_trial.hpp"
#include "core/error.hpp"
#include "store/file_system.hpp"
#include "store/results_db.hpp"
#include "store/results_summary.hpp"
#include "store/trial_claim.hpp"
#include "study/progress.hpp"
#include "study/runner.hpp"
#include "study/runner_math_threads.hpp"
#include "study/signals.hpp"
#include "study/study.hpp"

namespace {

using namespace needlesteer;
using namespace needlesteer::cli;  // and through it every layer (core/layers.hpp)

struct StudyArgs {
  std::string file, db, shard;
  std::vector<std::string> set, variants;
  std::vector<int> trial_indices;
  int threads = 0;
  int trials = 0;
  bool fresh = false;
  bool quiet = false;
  bool allow_network_fs = false;
};

// SQLite on a network file system is not supported: refuse it (or warn, for FUSE, which may be
// local, and with --allow-network-fs).
void check_file_system(const std::filesystem::path& db, bool allow) {
  const std::optional<FileSystemKind> fs = remote_file_system(db);
  if (!fs) return;
  const std::string why =
      "SQLite's locks and WAL's shared memory do not work across machines, so workers on two machines "
      "writing one database corrupt it. Use a database on local disk (--db); to spread a study over "
      "machines, run shards (--shard I/N) into local databases and combine them with `needlesteer merge`";
  if (fs->network && !allow)
    throw InputError(db.string(), "is on a network file system (" + fs->name + "), which is not supported: " + why +
                                      ". --allow-network-fs runs anyway (one process on one machine only)");
  std::cerr << "needlesteer: warning: " << db.string() << " is on "
            << (fs->network ? "a network file system (" + fs->name + ")"
                            : "a FUSE file system (a network one if it is sshfs, s3fs, ...)")
            << ": " << why << "\n";
}

// A live worker of another process holds trials of this database: --fresh would delete it under it.
void refuse_fresh_under_live_workers(const std::filesystem::path& db) {
  if (!std::filesystem::exists(db) || std::filesystem::file_size(db) == 0) return;
  ResultsDb results(db, ResultsDb::Open::kExisting);
  const double now = unix_now();
  int live = 0;
  std::string owner;
  for (const auto& [key, state] : results.trial_states())
    if (state.status == TrialStatus::kRunning && claim_is_live(state.owner, state.heartbeat, now, ClaimTiming{})) {
      ++live;
      owner = state.owner.value_or("");
    }
  if (live > 0)
    throw InputError(db.string(),
                     std::to_string(live) + " trial(s) are being run by another live worker (" + owner +
                         "): --fresh would delete the database under it; stop it first or use another --db");
}

// Removes a results database and its WAL files, after checking that it is ours.
void remove_database(const std::filesystem::path& db) {
  if (std::filesystem::exists(db)) {
    // Refuses to delete a foreign file; an empty one (sqlite3 creates it on a first look) holds nothing.
    if (std::filesystem::file_size(db) > 0) ResultsDb check(db, ResultsDb::Open::kExisting);
    std::filesystem::remove(db);
  }
  for (const char* suffix : {"-wal", "-shm"}) std::filesystem::remove(db.string() + suffix);
}

int run(const StudyArgs& args, bool trials_given) {
  pin_math_library_threads();
  StudyOverrides overrides;
  overrides.set = args.set;
  if (trials_given) overrides.trials = args.trials;
  const Study study = load_study(args.file, overrides);
  select_variants(study, args.variants);  // an unknown name fails before anything is touched
  const std::optional<Shard> shard = args.shard.empty() ? std::nullopt : std::optional(Shard::parse(args.shard));
  const int threads = resolve_threads(args.threads);
  std::filesystem::path db = args.db;
  if (db.empty()) db = std::filesystem::path("results") / (study.name + ".sqlite");
  if (db.has_parent_path()) std::filesystem::create_directories(db.parent_path());
  check_file_system(db, args.allow_network_fs);

  // A changed study is refused before the (possibly slow) programs are built; with --fresh the
  // old database goes only once the new study parsed and its programs were built.
  if (!args.fresh) prepare_database(db, study, shard, threads);
  const std::string base_dir = std::filesystem::path(args.file).parent_path().string();
  const auto programs =
      build_programs(study, [&](const VariantSpec& v) { return make_trial_program(v.config, base_dir); });
  if (args.fresh) {
    refuse_fresh_under_live_workers(db);
    remove_database(db);
  }

  StopFlag stop{false};
  StopSignals signals(stop);
  Progress progress(std::cerr, Progress::style_for_stderr(args.quiet));
  RunOptions options;
  options.threads = threads;
  options.shard = shard;
  options.variants = args.variants;
  options.trial_indices = args.trial_indices;
  options.stop = &stop;
  options.observer = &progress;
  const RunReport report = run_study(study, programs, db, options);

  if (!args.quiet) {
    ResultsDb results(db, ResultsDb::Open::kExisting);
    std::cerr << "needlesteer: this run ran " << report.ran << " trial(s)";
    if (report.taken_over > 0) std::cerr << " (" << report.taken_over << " taken over from stopped workers)";
    if (report.claimed_elsewhere > 0)
      std::cerr << "; other workers claimed " << report.claimed_elsewhere << " more first";
    if (report.held_by_others > report.taken_over)
      std::cerr << "; " << report.held_by_others - report.taken_over << " held by other live workers were left to them";
    std::cerr << "\n\n";
    print_variant_table(std::cerr, variant_stats(results.db()));
    std::cerr << (report.interrupted ? "interrupted: finished trials are kept, rerun to resume: " : "results: ")
              << db.string() << "\n";
  }
  return report.interrupted ? exit_code::kInterrupted : exit_code::kOk;
}

const cli::Registrar kRegister{
    "study", 10, [](CLI::App& app, int& result) {
      auto args = std::make_shared<StudyArgs>();
      auto* cmd = app.add_subcommand("study", "Run a study's trials into its results database (resumes)");
      cmd->add_option("file", args->file, "study file (.yaml)")->required();
      cmd->add_option("--db", args->db, "results database (default: results/<study name>.sqlite)");
      cmd->add_option("--threads", args->threads, "worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
      auto* trials = cmd->add_option("--trials", args->trials, "trials per variant (overrides study.trials)");
      cmd->add_option("--shard", args->shard, "run only trials with index % N == I (I/N, e.g. 0/4)");
      cmd->add_option("--variant", args->variants,
                      "run only this variant (by name; repeatable); a later run without it resumes the others");
      cmd->add_option("--trial", args->trial_indices,
                      "run only the trial with this index (repeatable): its seed and drawn values are those of the "
                      "whole study's trial");
      cmd->add_option("--set", args->set, "override a key: key.path=value (repeatable)");
      cmd->add_flag("--fresh", args->fresh, "delete the database first and start over");
      cmd->add_flag("--quiet", args->quiet, "no progress or summary on stderr");
      cmd->add_flag("--allow-network-fs", args->allow_network_fs,
                    "run even though the database is on a network file system (not supported: one process on one "
                    "machine only)");
      cmd->callback([args, trials, &result] { result = run(*args, trials->count() > 0); });
    }};

}  // namespace
