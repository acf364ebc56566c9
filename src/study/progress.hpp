#pragma once
#include "core/layers.hpp"
// Progress of a study run on stderr: a live bar (done/total, failures, rate, ETA) when stderr is
// a terminal, one line per `every` trials otherwise (logs, SLURM), nothing with --quiet; and the
// closing table per variant (trials by status, end tip error mean/std/median/max in mm).
#include <chrono>
#include <mutex>
#include <ostream>
#include <string>
#include <vector>

#include "store/results_summary.hpp"
#include "study/runner.hpp"

namespace needlesteer::study {

class Progress : public RunObserver {
 public:
  enum class Style { kBar, kLines, kQuiet };
  /// `every`: lines style prints one line per this many trials (0: about 20 lines per run).
  Progress(std::ostream& out, Style style, int every = 0);
  /// kBar if stderr is a terminal, else kLines (kQuiet when `quiet`).
  static Style style_for_stderr(bool quiet);

  void begin(int to_run, int already_final, int held_by_others) override;
  void committed(int variant_idx, TrialStatus status) override;
  void claimed_elsewhere() override;
  void took_over() override;
  void end() override;

 private:
  void render(bool final_line);
  std::ostream& out_;
  Style style_;
  int every_;
  std::mutex mutex_;
  int total_ = 0, done_ = 0, failures_ = 0;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

/// The per-variant table (a fixed-width text table, one row per variant).
void print_variant_table(std::ostream& out, const std::vector<VariantStats>& stats);

/// "1:05:09" / "4:07" / "12 s".
std::string format_duration(double seconds);

}  // namespace needlesteer::study
