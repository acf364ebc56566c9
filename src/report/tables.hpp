#pragma once
#include "core/layers.hpp"
// Table I (training runs: initial loss, final loss, best epoch) and Table II (phase timings
// MM / Inv / FE per controller at the end of insertion, ms and % of the step), as text tables.
#include <optional>
#include <string>
#include <vector>

#include "report/figure_inputs.hpp"
#include "report/text_table.hpp"

namespace needlesteer::report {

struct PhaseTimings {
  std::string controller;
  int trials = 0;      // finished trials with timings
  double mm_ms = 0.0;  // mean over trials of the end-of-insertion median (ms)
  double inv_ms = 0.0;
  double fe_ms = 0.0;
  double total_ms() const { return mm_ms + inv_ms + fe_ms; }
};

/// Per controller (all scenarios together), from trial.end_{mm,inv,fe}_ms; a trial whose columns
/// are NULL uses the medians of its last 10% of stored steps instead.
std::vector<PhaseTimings> phase_timings(const FigureInputs& inputs);
/// Rows "Controller: MM" with the share of the step (%) and the time (ms), as in the paper.
TextTable phase_timing_table(const std::vector<PhaseTimings>& timings, bool for_markdown);

/// Table I from the `training_run` tables of the databases (columns initial_loss, final_loss,
/// best_epoch and a name: scenario, name or model). nullopt, with the reason in `why`, when no
/// database holds such a table or rows.
std::optional<TextTable> training_table(const FigureInputs& inputs, std::string& why);

}  // namespace needlesteer::report
