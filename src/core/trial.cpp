#include "core/trial.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace needlesteer {
namespace {
constexpr std::array<std::string_view, 6> kStatusNames = {"pending", "running",  "done",
                                                          "failed",  "diverged", "interrupted"};

double median_of(std::vector<double> v) {
  if (v.empty()) return kNaN;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + static_cast<long>(mid)));
  return m;
}
}  // namespace

std::string_view to_string(TrialStatus s) { return kStatusNames[static_cast<size_t>(s)]; }

std::optional<TrialStatus> trial_status_from_string(std::string_view s) {
  for (size_t i = 0; i < kStatusNames.size(); ++i)
    if (kStatusNames[i] == s) return static_cast<TrialStatus>(i);
  return std::nullopt;
}

TrialSummary summarize(const TrialResult& r) {
  TrialSummary s;
  if (r.steps.empty()) return s;
  const StepSample& last = r.steps.back();
  s.end_tip_error = last.tip_error;
  s.end_theta1 = last.theta1;
  s.end_theta2 = last.theta2;
  s.end_rcm_error = last.rcm_error;
  s.end_depth = last.depth;
  double sum_e = 0, max_e = 0, sum_t1 = 0, sum_t2 = 0, sum_rcm = 0, sum_ms = 0;
  for (const StepSample& st : r.steps) {
    sum_e += st.tip_error;
    max_e = std::max(max_e, st.tip_error);
    sum_t1 += st.theta1;
    sum_t2 += st.theta2;
    sum_rcm += st.rcm_error;
    sum_ms += st.mm_ms + st.inv_ms + st.fe_ms;
  }
  const double n = static_cast<double>(r.steps.size());
  s.mean_tip_error = sum_e / n;
  s.max_tip_error = max_e;
  s.mean_theta1 = sum_t1 / n;
  s.mean_theta2 = sum_t2 / n;
  s.mean_rcm_error = sum_rcm / n;
  s.mean_step_ms = sum_ms / n;
  // End-of-insertion timings (Table II): medians over the last 10% of the recorded steps
  // (at least one), where the constraint count is at its largest.
  const size_t tail = std::max<size_t>(1, r.steps.size() / 10);
  std::vector<double> mm, inv, fe;
  for (size_t i = r.steps.size() - tail; i < r.steps.size(); ++i) {
    mm.push_back(r.steps[i].mm_ms);
    inv.push_back(r.steps[i].inv_ms);
    fe.push_back(r.steps[i].fe_ms);
  }
  s.end_mm_ms = median_of(mm);
  s.end_inv_ms = median_of(inv);
  s.end_fe_ms = median_of(fe);
  return s;
}

}  // namespace needlesteer
