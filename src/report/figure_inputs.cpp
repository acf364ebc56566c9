#include "report/figure_inputs.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string_view>

namespace needlesteer::report {
namespace {

int controller_rank(const std::string& c) {
  static const char* kKnown[] = {"fcn", "rfcn", "iso-constraint", "obj-constraint", "open-loop"};
  for (int i = 0; i < 5; ++i)
    if (c == kKnown[i]) return i;
  return 5;
}

std::string status_counts(const RunDatabase& db) {
  std::map<std::string, int> counts;
  for (const auto& v : db.variants())
    for (const auto& t : v.trials) ++counts[t.status];
  std::string out;
  for (const auto& [status, n] : counts) out += (out.empty() ? "" : ", ") + std::to_string(n) + " " + status;
  return out.empty() ? "no trial rows" : out;
}

bool model_based(const std::string& kind) { return kind == "iso-constraint" || kind == "obj-constraint"; }

}  // namespace

bool nearly_equal(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)); }

bool fixed_arc(const ScenarioInfo& s) { return s.max_curvature > 0.0 && s.min_curvature == s.max_curvature; }

std::pair<double, double> world_ratios(const RunDatabase& db, const VariantRow& v) {
  return {db.base().young_modulus / v.scenario.young_modulus,
          db.base().friction_coefficient / v.scenario.friction_coefficient};
}

std::pair<double, double> mismatch_ratios(const RunDatabase& db, const VariantRow& v) {
  const ScenarioInfo& s = v.scenario;
  if (model_based(v.controller)) return {s.model_young_modulus_scale, s.model_friction_scale};
  return world_ratios(db, v);
}

bool matched_reference(const RunDatabase& db, const VariantRow& v) {
  if (!model_based(v.controller)) return false;
  const auto [e, mu] = mismatch_ratios(db, v);
  const auto [we, wmu] = world_ratios(db, v);
  return nearly_equal(e, 1.0) && nearly_equal(mu, 1.0) && (!nearly_equal(we, 1.0) || !nearly_equal(wmu, 1.0));
}

namespace {
constexpr std::string_view kMatchedSuffix = " (model = world)";
}

std::string matched_series(const std::string& controller) { return controller + std::string(kMatchedSuffix); }

std::string guarded_series(const std::string& controller) { return controller + "-guarded"; }

std::string sweep_series(const RunDatabase& db, const VariantRow& v, SweepKind kind) {
  if (kind == SweepKind::kMismatch && matched_reference(db, v)) return matched_series(v.controller);
  return v.scenario.guarded ? guarded_series(v.controller) : v.controller;
}

bool split_generalization_name(const std::string& name, std::string& cell, std::string& controller) {
  const auto plus = name.rfind('+');
  if (plus == std::string::npos || plus == 0 || plus + 1 == name.size()) return false;
  cell = name.substr(0, plus);
  controller = name.substr(plus + 1);
  return true;
}

SweepKind sweep_kind(const RunDatabase& db) {
  std::string cell, controller;
  if (!db.variants().empty() && std::all_of(db.variants().begin(), db.variants().end(), [&](const VariantRow& v) {
        return split_generalization_name(v.name, cell, controller);
      }))
    return SweepKind::kGeneralization;
  // Then in this order: an internal model that is not the world; arcs of several fixed curvatures or
  // stiffnesses (whose learned variants also meet other worlds); a learned controller elsewhere.
  std::set<double> curvatures, stiffnesses;
  int arcs = 0;
  bool learned_elsewhere = false;
  for (const auto& v : db.variants()) {
    if (v.scenario.dataset) continue;
    const auto [e, mu] = mismatch_ratios(db, v);
    const bool differs = !nearly_equal(e, 1.0) || !nearly_equal(mu, 1.0);
    if (differs && model_based(v.controller)) return SweepKind::kMismatch;
    learned_elsewhere = learned_elsewhere || differs;
    if (fixed_arc(v.scenario)) {
      ++arcs;
      curvatures.insert(v.scenario.max_curvature);
      stiffnesses.insert(v.scenario.young_modulus);
    }
  }
  if (arcs >= 2 && (curvatures.size() >= 2 || stiffnesses.size() >= 2)) return SweepKind::kSteerability;
  return learned_elsewhere ? SweepKind::kMismatch : SweepKind::kNone;
}

std::string controller_label(const std::string& c) {
  if (c.ends_with(kMatchedSuffix))
    return controller_label(c.substr(0, c.size() - kMatchedSuffix.size())) + ", model = world";
  if (c.ends_with("-guarded")) return controller_label(c.substr(0, c.size() - 8)) + ", guarded";
  if (c == "fcn") return "FCN (MLP)";
  if (c == "rfcn") return "RFCN";
  if (c == "iso-constraint") return "Iso-constraint";
  if (c == "obj-constraint") return "Obj-constraint";
  if (c == "open-loop") return "Open-loop";
  return c;
}

int trial_count(const std::vector<const SeriesGroup*>& groups) {
  int n = 0;
  for (const auto* g : groups) n += static_cast<int>(g->trials.size());
  return n;
}

std::string trial_count_label(const std::vector<const SeriesGroup*>& groups) {
  std::vector<std::pair<std::string, int>> per;  // controller, trials over every scenario
  for (const auto* g : groups) {
    auto it = std::find_if(per.begin(), per.end(), [&](const auto& p) { return p.first == g->controller; });
    if (it == per.end()) it = per.insert(per.end(), {g->controller, 0});
    it->second += static_cast<int>(g->trials.size());
  }
  const int total = trial_count(groups);
  const auto trials = [](int n) { return std::to_string(n) + (n == 1 ? " finished trial" : " finished trials"); };
  if (per.empty()) return trials(0);
  if (std::all_of(per.begin(), per.end(), [&](const auto& p) { return p.second == per.front().second; }))
    return trials(per.front().second) + " x " + std::to_string(per.size()) +
           (per.size() == 1 ? " controller" : " controllers");
  std::string out = trials(total) + ":";
  for (size_t i = 0; i < per.size(); ++i)
    out += (i == 0 ? " " : ", ") + per[i].first + " " + std::to_string(per[i].second);
  return out;
}

FigureInputs::FigureInputs(const std::vector<std::filesystem::path>& files, std::vector<std::string>& messages) {
  for (const auto& f : files) {
    std::unique_ptr<RunDatabase> db;
    try {
      db = std::make_unique<RunDatabase>(f);
    } catch (const std::exception& e) {
      messages.push_back(std::string(e.what()) + " (skipped)");
      continue;
    }
    if (db->empty()) {
      messages.push_back(f.string() + ": empty database (no study stored; run `needlesteer study` first)");
      continue;
    }
    if (db->done_count() == 0) {
      messages.push_back(f.string() + ": study '" + db->study_name() + "' has no finished trials (" +
                         status_counts(*db) + ")");
      continue;
    }
    dbs_.push_back(std::move(db));
  }
  std::map<std::pair<int, std::string>, size_t> index;  // (scenario, controller) -> group
  std::set<std::string> seen;
  for (const auto& db : dbs_) {
    if (const SweepKind kind = sweep_kind(*db); kind != SweepKind::kNone) {  // drawn on its own (report/fig_sweeps.hpp)
      for (const auto& v : db->variants()) {
        if (v.scenario.dataset) continue;
        const std::string series = sweep_series(*db, v, kind);
        if (seen.insert(series).second) controllers_.push_back(series);
      }
      continue;
    }
    // A study with an rfcn variant is the liver experiment (paper IV.D) even on another mesh.
    const bool has_rfcn = std::any_of(db->variants().begin(), db->variants().end(),
                                      [](const VariantRow& v) { return v.controller == "rfcn"; });
    for (const auto& v : db->variants()) {
      if (v.scenario.dataset) continue;  // a dataset study's expert runs are not a comparison (its training runs are)
      const ScenarioKind kind = has_rfcn ? ScenarioKind::kLiver : v.scenario.kind;
      const std::string series = v.scenario.guarded ? guarded_series(v.controller) : v.controller;
      const auto key = std::make_pair(scenario_order(kind), series);
      auto it = index.find(key);
      if (it == index.end()) {
        it = index.emplace(key, groups_.size()).first;
        groups_.push_back({kind, series, {}});
      }
      for (const auto& t : v.trials)
        if (t.status == "done") groups_[it->second].trials.push_back({db.get(), &t});
    }
  }
  std::erase_if(groups_, [](const SeriesGroup& g) { return g.trials.empty(); });
  std::stable_sort(groups_.begin(), groups_.end(), [](const SeriesGroup& a, const SeriesGroup& b) {
    const int sa = scenario_order(a.scenario), sb = scenario_order(b.scenario);
    if (sa != sb) return sa < sb;
    const int ra = controller_rank(a.controller), rb = controller_rank(b.controller);
    return ra != rb ? ra < rb : a.controller < b.controller;
  });
  for (const auto& g : groups_)
    if (seen.insert(g.controller).second) controllers_.push_back(g.controller);
  std::stable_sort(controllers_.begin(), controllers_.end(), [](const std::string& a, const std::string& b) {
    const int ra = controller_rank(a), rb = controller_rank(b);
    return ra != rb ? ra < rb : a < b;
  });
}

std::vector<const SeriesGroup*> FigureInputs::select(bool liver) const {
  std::vector<const SeriesGroup*> out;
  for (const auto& g : groups_)
    if ((g.scenario == ScenarioKind::kLiver) == liver) out.push_back(&g);
  return out;
}

int FigureInputs::controller_index(const std::string& controller) const {
  const auto it = std::find(controllers_.begin(), controllers_.end(), controller);
  return static_cast<int>(it - controllers_.begin());
}

std::string FigureInputs::study_names(const std::vector<const SeriesGroup*>& groups) const {
  std::vector<std::string> names;
  for (const auto* g : groups)
    for (const auto& t : g->trials)
      if (std::find(names.begin(), names.end(), t.db->study_name()) == names.end()) names.push_back(t.db->study_name());
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace needlesteer::report
