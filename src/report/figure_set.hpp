#pragma once
#include "core/layers.hpp"
// `needlesteer figures`: the paper's figure set from stored runs (never re-simulated):
//   fig8   error vs time per gel scenario      fig8_error_vs_time.png + .csv
//   fig9   end-of-insertion box plots          fig9_end_errors.png + .csv
//   fig11  the liver scenario (RFCN vs iso)    fig11_liver.png + .csv
//   table1 training runs                       table1_training.md + .csv
//   table2 phase timings at end of insertion   table2_timings.md + .csv
//   mismatch     end error vs controller model / world (report/fig_sweeps.hpp)   mismatch.png + .csv
//   steerability end error vs curvature per stiffness                           steerability.png + .csv
//   convergence  difference to the finest mesh vs element size (report/fig_convergence.hpp)
//                                                             convergence.png + .csv, convergence_orders.csv
#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace needlesteer::report {

struct FigureOptions {
  std::filesystem::path out_dir = "results/figures";
  std::set<std::string> only;  // names above; empty: all
};

struct FigureReport {
  std::vector<std::filesystem::path> written;  // files written, in order
  std::vector<std::string> messages;           // what was absent or skipped, and why
  int drawn = 0;                               // figures and tables produced
};

/// The figure names `only` accepts.
const std::vector<std::string>& figure_names();

/// Draws what the databases allow; never throws for absent inputs (see messages). Throws
/// InputError for an unknown name in `only`, std::runtime_error when the output cannot be written.
FigureReport make_figures(const std::vector<std::filesystem::path>& databases, const FigureOptions& options);

}  // namespace needlesteer::report
