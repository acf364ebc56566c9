#pragma once
#include "core/layers.hpp"
// `needlesteer results DB --compare A B`: two variants of one study, paired by trial index.
// Trial i of every variant has the same seed and target, so the differences d_i = A_i - B_i over
// the trials done in both variants are paired observations; per metric: means, the mean
// difference with its 95% Student-t interval, the Wilcoxon signed-rank p-value and win counts.
#include <span>
#include <string>
#include <vector>

#include "report/paired_stats.hpp"
#include "store/sqlite.hpp"

namespace needlesteer::report {

struct MetricComparison {
  std::string key;    // JSON key, with the unit: end_error_mm, end_theta1_rad, ...
  std::string label;  // for the text table: "end error"
  std::string unit;   // "mm" or "rad"
  int n = 0;          // pairs where both values are stored
  double mean_a = 0.0, mean_b = 0.0;
  MeanCi diff;  // of d = A - B
  WilcoxonResult wilcoxon;
  int a_better = 0, b_better = 0, ties = 0;  // smaller is better for every metric
};

struct PairedComparison {
  std::string study;
  std::string a, b;                       // variant names
  int done_a = 0, done_b = 0;             // done trials of each
  int pairs = 0;                          // trial indices done in both
  std::vector<MetricComparison> metrics;  // end error, end angle, mean error, RCM push
};

/// One metric from paired values (in the metric's unit); pairs with a NaN on either side are left out.
MetricComparison compare_metric(std::span<const double> a, std::span<const double> b);

/// Reads the study's variants `a` and `b` and compares them. Throws InputError when the database
/// holds no study or a name is not a variant (the message lists the variant names).
PairedComparison compare_variants(Database& db, const std::string& a, const std::string& b);

/// An aligned text table (one row per metric) with a header naming the variants.
std::string comparison_text(const PairedComparison& c);
/// The same as one JSON object (NaN as null; io/json.hpp writes it).
std::string comparison_json(const PairedComparison& c);

}  // namespace needlesteer::report
