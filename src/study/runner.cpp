#include "study/runner.hpp"
#include "core/layers.hpp"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <map>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "io/host_name.hpp"
#include "io/key_suggestion.hpp"
#include "needlesteer/version.hpp"
#include "store/results_db.hpp"
#include "store/trial_writer.hpp"
#include "study/runner_math_threads.hpp"

namespace needlesteer::study {
namespace {

bool parse_int(std::string_view s, int& out) {
  const auto* end = s.data() + s.size();
  const auto [p, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && p == end;
}

// Runs one trial; never throws for trouble inside the trial (that is its recorded outcome).
TrialResult run_guarded(const TrialProgram& program, const TrialTask& task, const StopFlag& stop) {
  Stopwatch clock;
  TrialResult r = result_or_outcome([&] { return program.run(task.trial_index, task.seed, stop); });
  if (r.status == TrialStatus::kPending || r.status == TrialStatus::kRunning) {
    r.reason = "the trial program returned status '" + std::string(to_string(r.status)) + "'";
    r.status = TrialStatus::kFailed;
  }
  if (r.wall_s == 0.0) r.wall_s = clock.elapsed_ms() * 1e-3;
  return r;
}

}  // namespace

Shard Shard::parse(const std::string& text) {
  const auto slash = text.find('/');
  Shard s;
  if (slash == std::string::npos || !parse_int(std::string_view(text).substr(0, slash), s.index) ||
      !parse_int(std::string_view(text).substr(slash + 1), s.count) || s.count < 1 || s.index < 0 || s.index >= s.count)
    throw InputError("--shard", "expected I/N with 0 <= I < N (e.g. 0/4), got '" + text + "'");
  return s;
}

int resolve_threads(int requested) {
  if (requested < 0) throw InputError("--threads", "must be >= 0 (0: all cores), got " + std::to_string(requested));
  return requested > 0 ? requested : std::max(1, tbb::info::default_concurrency());
}

bool is_final(TrialStatus s) {
  return s == TrialStatus::kDone || s == TrialStatus::kFailed || s == TrialStatus::kDiverged;
}

std::vector<TrialTask> expand_trials(const Study& study, const std::optional<Shard>& shard) {
  std::vector<TrialTask> tasks;
  for (int i = 0; i < study.trials; ++i) {
    if (shard && !shard->holds(i)) continue;
    const std::uint64_t seed = trial_seed(study.seed, i);
    for (int v = 0; v < static_cast<int>(study.variants.size()); ++v) tasks.push_back({v, i, seed});
  }
  return tasks;
}

std::vector<int> select_variants(const Study& study, const std::vector<std::string>& names) {
  std::vector<int> out;
  for (int v = 0; v < static_cast<int>(study.variants.size()); ++v)
    if (names.empty() ||
        std::find(names.begin(), names.end(), study.variants[static_cast<size_t>(v)].name) != names.end())
      out.push_back(v);
  for (const std::string& n : names) {
    const bool known =
        std::any_of(study.variants.begin(), study.variants.end(), [&](const VariantSpec& v) { return v.name == n; });
    if (known) continue;
    std::vector<std::string> list;
    for (const VariantSpec& v : study.variants) list.push_back(v.name);
    throw InputError("--variant", "the study has no variant '" + n + "' (its variants: " + join(list) + ")");
  }
  return out;
}

void prepare_database(const std::filesystem::path& db_path, const Study& study, const std::optional<Shard>& shard,
                      int threads) {
  ResultsDb db(db_path, ResultsDb::Open::kCreate);
  const std::optional<std::string> shard_text = shard ? std::optional(shard->to_string()) : std::nullopt;
  const auto check_stored = [&](const StudyRecord* stored) {
    if (stored->content_hash != study.content_hash)
      throw InputError(db_path.string(), "holds a different version of study '" + stored->name + "' (content hash " +
                                             stored->content_hash + ", this study " + study.content_hash +
                                             "): the study file or its overrides changed. Use --fresh to start over "
                                             "(deletes this database) or --db to write elsewhere");
    if (stored->shard != shard_text)
      throw InputError(db_path.string(), "holds " + (stored->shard ? "shard " + *stored->shard : "the whole study") +
                                             ", this run asks for " +
                                             (shard_text ? "shard " + *shard_text : "the whole study") +
                                             ": use another --db (merge shards with `needlesteer merge`)");
  };
  if (auto stored = db.study()) return check_stored(&*stored);
  StudyRecord s;
  s.name = study.name;
  s.source_path = study.source_path;
  s.yaml = study.yaml_text;
  s.resolved_yaml = study.resolved_yaml;
  s.content_hash = study.content_hash;
  s.trials = study.trials;
  s.seed = study.seed;
  s.program_version = kVersion;
  s.git_revision = kGitRevision;
  s.host = host_name();
  s.threads = threads;
  s.shard = shard_text;
  s.created_at = utc_now_iso8601();
  std::vector<VariantRecord> variants;
  for (size_t i = 0; i < study.variants.size(); ++i) {
    const VariantSpec& v = study.variants[i];
    variants.push_back({0, static_cast<int>(i), v.name, v.controller, v.overrides_yaml, v.resolved_yaml});
  }
  // Another process may have created the study since the look above: then it is checked as one
  // found there.
  if (auto stored = db.insert_study_unless_present(s, variants)) check_stored(&*stored);
}

std::vector<std::unique_ptr<TrialProgram>> build_programs(const Study& study, const ProgramFactory& make_program) {
  std::vector<std::unique_ptr<TrialProgram>> programs;
  for (const VariantSpec& v : study.variants) {
    programs.push_back(make_program(v));
    NS_CHECK(programs.back() != nullptr, "the program factory returned null for variant " + v.name);
    if (!v.config.draws.empty()) programs.back() = std::make_unique<DrawnParameterProgram>(v, make_program);
  }
  return programs;
}

RunReport run_study(const Study& study, const std::vector<std::unique_ptr<TrialProgram>>& programs,
                    const std::filesystem::path& db_path, const RunOptions& options) {
  NS_CHECK(programs.size() == study.variants.size(), "run_study: one program per variant");
  RunReport report;
  report.threads = resolve_threads(options.threads);
  prepare_database(db_path, study, options.shard, report.threads);

  ResultsDb db(db_path, ResultsDb::Open::kExisting);
  const std::vector<VariantRecord> variants = db.variants();
  NS_CHECK(variants.size() == study.variants.size(), "stored variants differ from the study's");
  std::map<std::int64_t, int> idx_of_id;
  for (const VariantRecord& v : variants) idx_of_id[v.id] = v.idx;

  std::vector<TrialTask> all = expand_trials(study, options.shard);
  if (!options.variants.empty()) {
    const std::vector<int> keep = select_variants(study, options.variants);
    std::erase_if(all,
                  [&](const TrialTask& t) { return std::find(keep.begin(), keep.end(), t.variant_idx) == keep.end(); });
  }
  for (const int i : options.trial_indices)
    if (i < 0 || i >= study.trials)
      throw InputError("--trial", std::to_string(i) + " is not a trial of this study; expected 0 to " +
                                      std::to_string(study.trials - 1));
  if (!options.trial_indices.empty())
    std::erase_if(all, [&](const TrialTask& t) {
      return std::find(options.trial_indices.begin(), options.trial_indices.end(), t.trial_index) ==
             options.trial_indices.end();
    });
  // Trials to run: not final, those held by another live run last (claim_is_live).
  const std::map<TrialKey, TrialState> stored = db.trial_states();
  const double now = unix_now();
  std::vector<TrialTask> todo, held;
  std::vector<std::pair<TrialKey, std::uint64_t>> missing;
  for (const TrialTask& t : all) {
    const TrialKey key{variants[t.variant_idx].id, t.trial_index};
    const auto it = stored.find(key);
    if (it == stored.end()) {
      missing.push_back({key, t.seed});
      todo.push_back(t);
    } else if (!is_final(it->second.status)) {
      const bool live = it->second.status == TrialStatus::kRunning &&
                        claim_is_live(it->second.owner, it->second.heartbeat, now, options.claims);
      (live ? held : todo).push_back(t);
    }
  }
  db.add_pending(missing);
  db.begin_run(report.threads, host_name());
  report.skipped = static_cast<int>(all.size() - todo.size() - held.size());
  report.held_by_others = static_cast<int>(held.size());
  const size_t n_free = todo.size();
  todo.insert(todo.end(), held.begin(), held.end());

  RunObserver* observer = options.observer;
  if (observer) observer->begin(static_cast<int>(n_free), report.skipped, report.held_by_others);
  const StopFlag never_stop{false};
  const StopFlag& stop = options.stop ? *options.stop : never_stop;
  std::atomic<int> ran{0}, claimed_elsewhere{0}, taken_over{0};
  const ClaimRun claim_run;  // this run's owner, live in this process until the run returns
  {
    TrialWriter writer(
        db_path, 2 * static_cast<size_t>(report.threads) + 2,
        [&](const TrialKey& key, TrialStatus status) {
          if (observer) observer->committed(idx_of_id.at(key.variant_id), status);
        },
        claim_run.owner_text(), options.claims);
    const auto run_one = [&](size_t i) {
      const TrialTask& t = todo[i];
      if (stop.load() || writer.failed()) return;  // not started: stays pending for the next run
      const bool was_held = i >= n_free;
      const TrialKey key{variants[t.variant_idx].id, t.trial_index};
      if (!writer.claim(key, t.seed)) {  // another run holds it, or stored it meanwhile
        if (!was_held) {
          claimed_elsewhere.fetch_add(1);
          if (observer) observer->claimed_elsewhere();
        }
        return;
      }
      if (was_held) {
        taken_over.fetch_add(1);
        if (observer) observer->took_over();
      }
      pin_math_threads_in_this_thread();
      writer.finished(key, t.seed, run_guarded(*programs[t.variant_idx], t, stop));
      ran.fetch_add(1);
    };
    if (report.threads == 1) {
      for (size_t i = 0; i < todo.size(); ++i) run_one(i);  // the calling thread is the one worker
    } else {
      tbb::task_arena arena(report.threads);
      arena.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<size_t>(0, todo.size(), 1),
            [&](const tbb::blocked_range<size_t>& r) {
              for (size_t i = r.begin(); i != r.end(); ++i) run_one(i);
            },
            tbb::simple_partitioner());
      });
    }
    writer.close();
    // A trial run here whose result another worker stored first (it took this run's claim over):
    // the stored result is the same; count it as run elsewhere.
    claimed_elsewhere.fetch_add(writer.lost());
  }
  report.claimed_elsewhere = claimed_elsewhere.load();
  report.taken_over = taken_over.load();
  report.ran = ran.load();
  report.interrupted = stop.load();
  db.finish_run();
  if (observer) observer->end();
  return report;
}

}  // namespace needlesteer::study
