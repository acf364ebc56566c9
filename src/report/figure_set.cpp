#include "report/figure_set.hpp"
#include "core/layers.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "report/fig_convergence.hpp"
#include "report/fig_end_errors.hpp"
#include "report/fig_error_time.hpp"
#include "report/fig_generalization.hpp"
#include "report/fig_sweeps.hpp"
#include "report/figure_inputs.hpp"
#include "report/tables.hpp"

namespace needlesteer::report {
namespace {

std::string title_for(const char* figure, const FigureInputs& in, const std::vector<const SeriesGroup*>& groups) {
  return std::string(figure) + " - " + in.study_names(groups) + " (" + trial_count_label(groups) + ")";
}

}  // namespace

const std::vector<std::string>& figure_names() {
  static const std::vector<std::string> k{"fig8",     "fig9",         "fig11",       "table1",        "table2",
                                          "mismatch", "steerability", "convergence", "generalization"};
  return k;
}

FigureReport make_figures(const std::vector<std::filesystem::path>& databases, const FigureOptions& options) {
  for (const auto& name : options.only)
    if (std::find(figure_names().begin(), figure_names().end(), name) == figure_names().end())
      throw InputError("--only",
                       "unknown figure '" + name +
                           "' (expected fig8, fig9, fig11, table1, table2, mismatch, steerability, convergence, "
                           "generalization)");
  auto wanted = [&](const char* n) { return options.only.empty() || options.only.count(n) > 0; };
  FigureReport rep;
  const FigureInputs in(databases, rep.messages);
  std::filesystem::create_directories(options.out_dir);
  auto out = [&](const std::string& file) {
    rep.written.push_back(options.out_dir / file);
    return rep.written.back();
  };
  const auto gel = in.select(false), liver = in.select(true);
  auto all = gel;
  all.insert(all.end(), liver.begin(), liver.end());

  // Fig. 8 and 11: the error-vs-time figure of `runs` and its CSV, or why it is absent.
  auto error_time_figure = [&](const std::string& key, const auto& runs, const char* title, const std::string& stem,
                               const std::string& absent) {
    const auto curves = error_time_curves(runs, rep.messages);
    if (curves.empty()) {
      rep.messages.push_back(key + ": absent: " + absent);
      return;
    }
    draw_error_time_figure(in, curves, title_for(title, in, runs), out(stem + ".png"));
    write_text_file(out(stem + ".csv"), to_csv(error_time_table(curves)));
    ++rep.drawn;
  };
  if (wanted("fig8"))
    error_time_figure("fig8", gel, "Fig. 8: tracking error during insertion", "fig8_error_vs_time",
                      "no finished gel trials with stored steps");
  if (wanted("fig9")) {
    if (gel.empty()) {
      rep.messages.push_back("fig9: absent: no finished gel trials");
    } else {
      const auto boxes = end_error_boxes(gel);
      draw_end_error_figure(in, boxes, title_for("Fig. 9: error at the end of insertion", in, gel),
                            out("fig9_end_errors.png"));
      write_text_file(out("fig9_end_errors.csv"), to_csv(end_error_table(boxes)));
      ++rep.drawn;
    }
  }
  if (wanted("fig11"))
    error_time_figure("fig11", liver, "Fig. 11: liver with respiration", "fig11_liver",
                      "no liver runs (a study on a Gmsh/liver mesh or with an rfcn controller)");
  if (wanted("table1")) {
    std::string why;
    if (const auto t = training_table(in, why)) {
      write_text_file(out("table1_training.md"),
                      "Table I: training results: initial vs. final loss and best epoch.\n\n" + to_markdown(*t));
      write_text_file(out("table1_training.csv"), to_csv(*t));
      ++rep.drawn;
    } else {
      rep.messages.push_back("table1: absent: " + why);
    }
  }
  if (wanted("table2")) {
    const auto timings = phase_timings(in);
    if (timings.empty()) {
      rep.messages.push_back("table2: absent: no finished trials with phase timings");
    } else {
      write_text_file(out("table2_timings.md"),
                      "Table II: computation time per step at the end of insertion (mean over " +
                          std::to_string(trial_count(all)) + " finished trials of " + in.study_names(all) +
                          "). MM: mechanical matrices, Inv: inverse loop (controller), FE: FE resolution.\n\n" +
                          to_markdown(phase_timing_table(timings, true)));
      write_text_file(out("table2_timings.csv"), to_csv(phase_timing_table(timings, false)));
      ++rep.drawn;
    }
  }
  const struct {
    const char* name;
    SweepKind kind;
    const char* title;
    const char* absent;
  } sweeps[] = {
      {"mismatch", SweepKind::kMismatch, "Controller model vs world: end error",
       "no study whose controllers' model differs from the world (controller.internal_model; "
       "studies/mismatch_gel.yaml)"},
      {"steerability", SweepKind::kSteerability, "Steerability: end error vs curvature and stiffness",
       "no study of fixed-curvature arcs at several curvatures or stiffnesses (studies/steerability_gel.yaml)"},
  };
  for (const auto& sw : sweeps) {
    if (!wanted(sw.name)) continue;
    const SweepFigure fig = sweep_figure(in, sw.kind);
    for (const auto& why : fig.skipped) rep.messages.push_back(std::string(sw.name) + ": left out " + why);
    int finished = 0;
    std::vector<std::string> studies;
    for (const auto& b : fig.boxes) {
      // The mismatch figure draws its base variants (ratio 1) in both panels: counted once.
      if (sw.kind == SweepKind::kMismatch && b.panel == 1 && nearly_equal(b.x, 1.0)) continue;
      finished += b.distance.n;
      if (std::find(studies.begin(), studies.end(), b.study) == studies.end()) studies.push_back(b.study);
    }
    if (finished == 0) {
      rep.messages.push_back(std::string(sw.name) + ": absent: " + sw.absent);
      continue;
    }
    std::string names;
    for (const auto& n : studies) names += (names.empty() ? "" : ", ") + n;
    const std::string file = std::string(sw.name);
    draw_sweep_figure(in, fig,
                      std::string(sw.title) + " - " + names + " (" + std::to_string(finished) + " finished trials)",
                      out((file + ".png").c_str()));
    write_text_file(out((file + ".csv").c_str()), to_csv(sweep_table(fig)));
    ++rep.drawn;
  }
  if (wanted("generalization")) {
    const GeneralizationFigure fig = generalization_figure(in);
    int finished = 0;
    std::string studies;
    for (const auto& b : fig.boxes) {
      finished += b.done;
      if (!b.study.empty() && studies.find(b.study) == std::string::npos)
        studies += (studies.empty() ? "" : ", ") + b.study;
    }
    if (finished == 0) {
      rep.messages.push_back(
          "generalization: absent: no study whose variants are named <cell>+<controller> "
          "(studies/generalization_gel.yaml)");
    } else {
      draw_generalization_figure(fig,
                                 "Generalization: mean end error per condition - " + studies + " (" +
                                     std::to_string(finished) + " finished trials)",
                                 out("generalization.png"));
      write_text_file(out("generalization.csv"), to_csv(generalization_table(fig)));
      ++rep.drawn;
    }
  }
  if (wanted("convergence")) {
    const ConvergenceFigure fig = convergence_figure(in);
    for (const auto& why : fig.skipped) rep.messages.push_back("convergence: left out " + why);
    if (fig.series.empty()) {
      rep.messages.push_back(
          "convergence: absent: no study of one trial on three or more box meshes that differ only in their "
          "cells (studies/convergence_gel.yaml)");
    } else {
      std::string names;
      for (const auto& s : fig.series)
        if (names.find(s.study) == std::string::npos) names += (names.empty() ? "" : ", ") + s.study;
      draw_convergence_figure(in, fig,
                              "Mesh convergence: difference to the finest mesh against element size - " + names,
                              out("convergence.png"));
      write_text_file(out("convergence.csv"), to_csv(convergence_table(fig)));
      write_text_file(out("convergence_orders.csv"), to_csv(convergence_order_table(fig)));
      ++rep.drawn;
    }
  }
  return rep;
}

}  // namespace needlesteer::report
