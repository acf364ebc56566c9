#include "report/tables.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>

namespace needlesteer::report {

std::vector<PhaseTimings> phase_timings(const FigureInputs& inputs) {
  std::vector<PhaseTimings> out;
  for (const auto& c : inputs.controllers()) {
    PhaseTimings p{c, 0, 0.0, 0.0, 0.0};
    for (const auto& g : inputs.groups()) {
      if (g.controller != c) continue;
      for (const auto& ref : g.trials) {
        std::array<double, 3> ms{ref.trial->end_mm_ms, ref.trial->end_inv_ms, ref.trial->end_fe_ms};
        if (!std::isfinite(ms[0]) || !std::isfinite(ms[1]) || !std::isfinite(ms[2]))
          ms = ref.db->end_phase_ms(ref.trial->id);
        if (!std::isfinite(ms[0]) || !std::isfinite(ms[1]) || !std::isfinite(ms[2])) continue;
        p.mm_ms += ms[0];
        p.inv_ms += ms[1];
        p.fe_ms += ms[2];
        ++p.trials;
      }
    }
    if (p.trials == 0) continue;
    p.mm_ms /= p.trials;
    p.inv_ms /= p.trials;
    p.fe_ms /= p.trials;
    out.push_back(p);
  }
  return out;
}

TextTable phase_timing_table(const std::vector<PhaseTimings>& timings, bool for_markdown) {
  TextTable t;
  if (for_markdown) t.header = {"Step \\ Metric", "Computation (%)", "Time (ms)", "Trials"};
  else t.header = {"controller", "phase", "share_pct", "time_ms", "trials"};
  for (const auto& p : timings) {
    const double total = p.total_ms();
    const std::pair<const char*, double> phases[] = {{"MM", p.mm_ms}, {"Inv", p.inv_ms}, {"FE", p.fe_ms}};
    for (const auto& [name, ms] : phases) {
      const double pct = total > 0.0 ? 100.0 * ms / total : NAN;
      if (for_markdown)
        t.rows.push_back({controller_label(p.controller) + ": " + name, fixed_number(pct, 2), fixed_number(ms, 3),
                          std::to_string(p.trials)});
      else t.rows.push_back({p.controller, name, csv_number(pct), csv_number(ms), std::to_string(p.trials)});
    }
  }
  return t;
}

std::optional<TextTable> training_table(const FigureInputs& inputs, std::string& why) {
  TextTable t;
  t.header = {"Scenario", "Model", "Initial Loss", "Final Loss", "Best Epoch", "Study"};
  int tables = 0;
  for (const auto& db : inputs.databases()) {
    const auto& r = db->reader();
    if (!r.has_table("training_run")) continue;
    ++tables;
    const auto cols = r.columns("training_run");
    auto has = [&](const char* c) { return std::find(cols.begin(), cols.end(), c) != cols.end(); };
    if (!has("initial_loss") || !has("final_loss") || !has("best_epoch")) {
      why = db->path().string() + ": training_run lacks initial_loss, final_loss or best_epoch";
      continue;
    }
    std::string label = "'" + db->study_name() + "'";
    for (const char* c : {"scenario", "name", "model"})
      if (has(c)) {
        label = c;
        break;
      }
    const std::string model = has("name") ? "name" : "''";
    // Interrupted runs are not results (their model is the best so far, not the run's).
    const std::string where = has("status") ? " WHERE status IN ('done', 'imported')" : "";
    auto st = r.prepare("SELECT " + label + ", " + model + ", initial_loss, final_loss, best_epoch FROM training_run" +
                        where + " ORDER BY 1, 2");
    while (st.step())
      t.rows.push_back({st.text_at(0), st.text_at(1), fixed_number(st.real_at(2), 4), fixed_number(st.real_at(3), 4),
                        st.is_null(4) ? "-" : std::to_string(st.int_at(4)), db->study_name()});
  }
  if (!t.rows.empty()) return t;
  if (why.empty())
    why = tables == 0 ? "no database has a training_run table (training runs are stored by `needlesteer train`)"
                      : "the training_run tables hold no rows";
  return std::nullopt;
}

}  // namespace needlesteer::report
