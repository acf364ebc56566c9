#pragma once
#include "core/layers.hpp"
// Writes trial outcomes into a results database: one transaction per finished trial (its row
// with the summary metrics of core/trial.hpp `summarize`, its step series and needle shapes),
// so a crash never leaves half a trial and loses at most the trials still in flight.
// Holds prepared statements on one connection; used by the writer thread only. With an owner
// (store/trial_claim.hpp) it claims trials, refreshes its claims' heartbeat and releases a claim
// when it stores the trial; a result is never stored over another result.
#include <cstdint>
#include <memory>

#include "core/trial.hpp"
#include "store/results_db.hpp"
#include "store/sqlite.hpp"
#include "store/trial_claim.hpp"

namespace needlesteer::store {

class TrialRecorder {
 public:
  /// `owner`: the claim owner text of this run (empty: claims are not used, e.g. tests).
  explicit TrialRecorder(Database& db, std::string owner = {}, ClaimTiming timing = {});
  ~TrialRecorder();
  TrialRecorder(const TrialRecorder&) = delete;
  TrialRecorder& operator=(const TrialRecorder&) = delete;

  /// Claims a trial for this run in one transaction: true when it is now `running` with this
  /// owner and a fresh heartbeat; false when it holds a result already or a live claim of
  /// another run (claim_is_live).
  bool claim(const TrialKey& key, std::uint64_t seed);
  /// Marks a trial `running` unconditionally (no claim check; tests and callers without claims).
  void mark_running(const TrialKey& key, std::uint64_t seed);
  /// Refreshes the heartbeat of every trial this run holds (one statement).
  void heartbeat();
  /// Stores a finished trial (any status) in one transaction, replacing what a previous
  /// (interrupted) attempt left and releasing the claim. Returns false, storing nothing, when the
  /// trial holds a result already (another worker stored it first), or when `result` is not a
  /// result (interrupted) and another run has taken the trial over.
  bool record(const TrialKey& key, std::uint64_t seed, const TrialResult& result);

 private:
  struct Statements;
  Database& db_;
  std::string owner_;
  ClaimTiming timing_;
  std::unique_ptr<Statements> st_;
};

/// Needle nodes as the `shape.nodes` blob: little-endian float64 x, y, z per node.
std::string encode_shape_nodes(const NeedleShape& shape);

}  // namespace needlesteer::store
