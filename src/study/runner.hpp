#pragma once
#include "core/layers.hpp"
// Runs a study's trials in parallel into its results database (docs/design.md, "Storage").
//
// Trials: variant x trial index; trial i of every variant has seed trial_seed(study.seed, i), so
// the variants are compared on identical trials. A shard I/N runs the trials with i % N == I.
// oneTBB runs the trials on `threads` workers; each finished trial goes to the single writer
// thread (store/trial_writer.hpp), which commits it in its own transaction. A trial's stored
// result depends only on (resolved study, variant, trial index): not on threads, order or shard.
//
// Resume rules: `done`, `failed` and `diverged` are results and are kept; `pending`, `running`
// (left by a crash) and `interrupted` trials are run again. A database holding another study
// (content hash) or another shard is refused.
//
// Several processes on one database (one machine; store/trial_claim.hpp): each run claims a
// trial in a transaction just before running it (the writer thread does it, and refreshes the
// heartbeat of this run's claims), so two runs never hold one trial at once. A `running` trial
// with a live claim of another run is left to it; one whose claim is not live (its heartbeat
// older than ClaimTiming::stale_after_s, or its owner on this host gone) is taken over. Trials
// held by others go to the end of this run's list: by the time a worker reaches them they are
// finished, or their owner died. The stored results are the same whichever process runs what.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/trial.hpp"
#include "store/trial_claim.hpp"
#include "study/drawn_program.hpp"
#include "study/study.hpp"

namespace needlesteer::study {

/// "--shard I/N": this run holds the trials with trial_index % count == index.
struct Shard {
  int index = 0;
  int count = 1;
  /// Parses "I/N" (0 <= I < N); throws InputError naming `text` otherwise.
  static Shard parse(const std::string& text);
  std::string to_string() const { return std::to_string(index) + "/" + std::to_string(count); }
  bool holds(int trial_index) const { return trial_index % count == index; }
};

/// Receives progress events on the writer thread (see study/progress.hpp).
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  /// Before the first trial: how many will run now, how many the database already held, and how
  /// many are held (`running`) by other live workers.
  virtual void begin(int to_run, int already_final, int held_by_others) = 0;
  /// After a finished trial was committed.
  virtual void committed(int variant_idx, TrialStatus status) = 0;
  /// A trial counted in to_run that another worker claimed (or stored) first: one fewer to run.
  virtual void claimed_elsewhere() {}
  /// A trial counted as held by others whose claim went stale: taken over, one more to run.
  virtual void took_over() {}
  virtual void end() = 0;
};

struct RunOptions {
  int threads = 0;  // worker threads; 0: all cores
  std::optional<Shard> shard;
  std::vector<std::string> variants;  // run only these variants (by name; empty: all)
  std::vector<int> trial_indices;     // run only these trial indices (`--trial`; empty: all)
  const StopFlag* stop = nullptr;     // set by the signal handler: start no more trials
  RunObserver* observer = nullptr;
  ClaimTiming claims;  // heartbeat period and stale limit (tests shorten them)
};

struct RunReport {
  int threads = 0;            // workers used
  int ran = 0;                // trials run by this call
  int skipped = 0;            // trials already final in the database
  int held_by_others = 0;     // at the start: trials `running` under a live claim of another run
  int claimed_elsewhere = 0;  // trials another run claimed or stored before this one could
  int taken_over = 0;         // trials this run took over from a claim that was not live
  bool interrupted = false;   // the stop flag was raised: some trials did not run
};

/// The trials a run of `study` holds (trial-major: all variants of trial 0, then trial 1, ...).
struct TrialTask {
  int variant_idx = 0;
  int trial_index = 0;
  std::uint64_t seed = 0;
};
std::vector<TrialTask> expand_trials(const Study& study, const std::optional<Shard>& shard);

/// Study indices of the named variants (`--variant`), in study order; all when `names` is empty.
/// InputError naming the study's variants for an unknown name.
std::vector<int> select_variants(const Study& study, const std::vector<std::string>& names);

/// Whether a stored status is kept on resume (a result) or run again.
bool is_final(TrialStatus s);

/// Opens (or creates) the database for `study`: inserts the study on first use, refuses another
/// study or shard (InputError suggesting --fresh or another --db).
void prepare_database(const std::filesystem::path& db_path, const Study& study, const std::optional<Shard>& shard,
                      int threads);

/// One program per variant (in study order), built before any database is touched so that a
/// bad mesh or model file fails before --fresh deletes anything. A variant with drawn keys gets
/// a DrawnParameterProgram, which builds each trial's program from its drawn values (its
/// placeholder program is built here once, as that check).
std::vector<std::unique_ptr<TrialProgram>> build_programs(const Study& study, const ProgramFactory& make_program);

/// Runs the trials of `study` not yet final in `db_path` (prepares the database first).
RunReport run_study(const Study& study, const std::vector<std::unique_ptr<TrialProgram>>& programs,
                    const std::filesystem::path& db_path, const RunOptions& options);

/// Number of worker threads `requested` means (0: the cores available to this process).
int resolve_threads(int requested);

}  // namespace needlesteer::study
