#pragma once
// Writes trial outcomes into a results database: one transaction per finished trial (its row
// with the summary metrics of core/trial.hpp `summarize`, its step series and needle shapes),
// so a crash never leaves half a trial and loses at most the trials still in flight.
// Holds prepared statements on one connection; used by the writer thread only.
#include <cstdint>
#include <memory>

#include "core/trial.hpp"
#include "store/results_db.hpp"
#include "store/sqlite.hpp"

namespace needlesteer {

class TrialRecorder {
 public:
  explicit TrialRecorder(Database& db);
  ~TrialRecorder();
  TrialRecorder(const TrialRecorder&) = delete;
  TrialRecorder& operator=(const TrialRecorder&) = delete;

  /// Marks a trial `running` (a trial left `running` after a crash is rerun on resume).
  void mark_running(const TrialKey& key, std::uint64_t seed);
  /// Stores a finished trial (any final status) in one transaction, replacing what a previous
  /// (interrupted) attempt left.
  void record(const TrialKey& key, std::uint64_t seed, const TrialResult& result);

 private:
  struct Statements;
  Database& db_;
  std::unique_ptr<Statements> st_;
};

/// Needle nodes as the `shape.nodes` blob: little-endian float64 x, y, z per node.
std::string encode_shape_nodes(const NeedleShape& shape);

}  // namespace needlesteer
