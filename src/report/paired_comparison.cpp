#include "report/paired_comparison.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <sstream>
#include <vector>

#include "core/error.hpp"
#include "io/json.hpp"

namespace needlesteer::report {
namespace {

struct MetricDef {
  const char* key;
  const char* label;
  const char* unit;
  double scale;  // SI -> unit
};

// Columns 1..8 of kPairsSql, as (A, B) pairs in this order.
constexpr MetricDef kMetrics[] = {
    {"end_error_mm", "end error", "mm", 1e3},
    {"end_theta1_rad", "end angle", "rad", 1.0},
    {"mean_error_mm", "mean error", "mm", 1e3},
    {"rcm_push_mm", "RCM push", "mm", 1e3},
};

constexpr const char* kPairsSql =
    "SELECT ta.trial_index, ta.end_tip_error, tb.end_tip_error, ta.end_theta1, tb.end_theta1,"
    " ta.mean_tip_error, tb.mean_tip_error, ta.end_rcm_error, tb.end_rcm_error"
    " FROM trial ta JOIN trial tb ON tb.trial_index = ta.trial_index"
    " WHERE ta.variant_id = ?1 AND tb.variant_id = ?2 AND ta.status = 'done' AND tb.status = 'done'"
    " ORDER BY ta.trial_index";

std::string fmt(const char* f, double v) {
  if (!std::isfinite(v)) return "-";
  char buf[48];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// Cells padded to their column's width: the first column left-aligned, the others right-aligned.
std::string aligned(const std::vector<std::vector<std::string>>& rows) {
  std::vector<size_t> width;
  for (const auto& r : rows)
    for (size_t i = 0; i < r.size(); ++i) {
      if (width.size() <= i) width.push_back(0);
      width[i] = std::max(width[i], r[i].size());
    }
  std::string out;
  for (const auto& r : rows) {
    for (size_t i = 0; i < r.size(); ++i) {
      const std::string pad(width[i] - r[i].size(), ' ');
      out += i == 0 ? r[i] + pad : "  " + pad + r[i];
    }
    out += "\n";
  }
  return out;
}

std::int64_t variant_id(Database& db, const std::string& name) {
  Statement st(db, "SELECT id FROM variant WHERE name = ?1");
  st.bind(1, name);
  if (st.step()) return st.column_int(0);
  std::string names;
  Statement all(db, "SELECT name FROM variant ORDER BY idx");
  while (all.step()) names += (names.empty() ? "" : ", ") + all.column_text(0);
  throw InputError("--compare", "no variant '" + name + "' in " + db.path().string() +
                                    " (it has: " + (names.empty() ? "none" : names) + ")");
}

int done_count(Database& db, std::int64_t variant) {
  Statement st(db, "SELECT COUNT(*) FROM trial WHERE variant_id = ?1 AND status = 'done'");
  st.bind(1, variant);
  return st.step() ? static_cast<int>(st.column_int(0)) : 0;
}

}  // namespace

MetricComparison compare_metric(std::span<const double> a, std::span<const double> b) {
  MetricComparison m;
  std::vector<double> d;
  double sum_a = 0.0, sum_b = 0.0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) {
    if (std::isnan(a[i]) || std::isnan(b[i])) continue;  // a NULL metric: not a pair for it
    sum_a += a[i];
    sum_b += b[i];
    d.push_back(a[i] - b[i]);
    if (a[i] < b[i]) ++m.a_better;
    else if (b[i] < a[i]) ++m.b_better;
    else ++m.ties;
  }
  m.n = static_cast<int>(d.size());
  m.mean_a = m.n ? sum_a / m.n : std::nan("");
  m.mean_b = m.n ? sum_b / m.n : std::nan("");
  m.diff = mean_ci(d);
  m.wilcoxon = wilcoxon_signed_rank(d);
  return m;
}

PairedComparison compare_variants(Database& db, const std::string& a, const std::string& b) {
  PairedComparison c;
  {
    Statement st(db, "SELECT name FROM study");
    if (!st.step()) throw InputError(db.path().string(), "holds no study yet");
    c.study = st.column_text(0);
  }
  c.a = a;
  c.b = b;
  const std::int64_t id_a = variant_id(db, a), id_b = variant_id(db, b);
  c.done_a = done_count(db, id_a);
  c.done_b = done_count(db, id_b);
  constexpr size_t kN = std::size(kMetrics);
  std::vector<double> va[kN], vb[kN];
  Statement st(db, kPairsSql);
  st.bind(1, id_a).bind(2, id_b);
  while (st.step()) {
    ++c.pairs;
    for (size_t k = 0; k < kN; ++k) {
      va[k].push_back(st.column_double(static_cast<int>(1 + 2 * k)) * kMetrics[k].scale);
      vb[k].push_back(st.column_double(static_cast<int>(2 + 2 * k)) * kMetrics[k].scale);
    }
  }
  for (size_t k = 0; k < kN; ++k) {
    MetricComparison m = compare_metric(va[k], vb[k]);
    m.key = kMetrics[k].key;
    m.label = kMetrics[k].label;
    m.unit = kMetrics[k].unit;
    c.metrics.push_back(std::move(m));
  }
  return c;
}

std::string comparison_text(const PairedComparison& c) {
  std::ostringstream out;
  out << "paired comparison of study " << c.study << ": A = " << c.a << ", B = " << c.b
      << " (d = A - B; smaller is better)\n"
      << "done trials: " << c.a << " " << c.done_a << ", " << c.b << " " << c.done_b << "; " << c.pairs
      << " pair(s) done in both\n\n";
  std::vector<std::vector<std::string>> rows{{"metric", "n", "mean " + c.a, "mean " + c.b, "mean d", "95% CI of d",
                                              "Wilcoxon p", "test", c.a + " better", c.b + " better", "ties"}};
  for (const auto& m : c.metrics) {
    const std::string ci =
        std::isfinite(m.diff.lo) ? "[" + fmt("%.4f", m.diff.lo) + ", " + fmt("%.4f", m.diff.hi) + "]" : "-";
    rows.push_back({m.label + " (" + m.unit + ")", std::to_string(m.n), fmt("%.4f", m.mean_a), fmt("%.4f", m.mean_b),
                    fmt("%.4f", m.diff.mean), ci, fmt("%.4g", m.wilcoxon.p), to_string(m.wilcoxon.method),
                    std::to_string(m.a_better), std::to_string(m.b_better), std::to_string(m.ties)});
  }
  out << aligned(rows)
      << "\nCI: Student t, n-1 degrees of freedom. Wilcoxon signed-rank, two-sided, zero differences dropped;\n"
         "exact: exact distribution (n <= 25, no ties or zeros); normal: normal approximation with tie and\n"
         "continuity correction.\n";
  return out.str();
}

std::string comparison_json(const PairedComparison& c) {
  io::Json metrics = io::Json::object();
  for (const MetricComparison& m : c.metrics) {
    const WilcoxonResult& w = m.wilcoxon;
    metrics[m.key] = {{"unit", m.unit},
                      {"n", m.n},
                      {"mean_a", m.mean_a},
                      {"mean_b", m.mean_b},
                      {"mean_diff", m.diff.mean},
                      {"sd_diff", m.diff.sd},
                      {"ci95", {m.diff.lo, m.diff.hi}},
                      {"wilcoxon",
                       {{"p", w.p},
                        {"method", to_string(w.method)},
                        {"w_plus", w.w_plus},
                        {"w_minus", w.w_minus},
                        {"z", w.z},
                        {"nonzero", w.n},
                        {"zeros", w.zeros},
                        {"tied_ranks", w.ties}}},
                      {"a_better", m.a_better},
                      {"b_better", m.b_better},
                      {"ties", m.ties}};
  }
  const io::Json j = {{"study", c.study},
                      {"a", c.a},
                      {"b", c.b},
                      {"difference", "a - b"},
                      {"done", {{"a", c.done_a}, {"b", c.done_b}}},
                      {"pairs", c.pairs},
                      {"confidence_level", 0.95},
                      {"metrics", std::move(metrics)}};
  return io::json_text(j, io::JsonLayout::kIndented) + "\n";
}

}  // namespace needlesteer::report
