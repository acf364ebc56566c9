#pragma once
#include "core/layers.hpp"
// SIGINT/SIGTERM during a study: the first signal raises the StopFlag (no new trials start;
// running trials see the flag and end `interrupted`; everything is committed; the CLI exits
// with code 130); a second signal exits at once with 130 (the database stays consistent:
// SQLite commits are atomic, finished trials are kept, the next run resumes).
#include "core/trial.hpp"

namespace needlesteer::study {

/// Installs the handlers for its lifetime (one at a time) and restores the previous ones.
class StopSignals {
 public:
  explicit StopSignals(StopFlag& flag);
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
};

}  // namespace needlesteer::study
