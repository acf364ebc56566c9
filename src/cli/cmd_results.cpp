// needlesteer results DB [--json]: what a results database holds: the study, its variants, trial
// counts by status, end-of-insertion errors (mean, std, median, max) and mean phase timings.
// With --compare A B: a paired comparison of two variants instead (report/paired_comparison.hpp).
// Data on stdout (a text table, or JSON); read-only, and never blocks a running study (WAL).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "core/error.hpp"
#include "io/json.hpp"
#include "report/paired_comparison.hpp"
#include "store/results_db.hpp"
#include "store/results_summary.hpp"
#include "study/progress.hpp"

namespace {

using namespace needlesteer;
using namespace needlesteer::cli;  // and through it every layer (core/layers.hpp)

io::Json optional_text(const std::optional<std::string>& s) { return s ? io::Json(*s) : io::Json(); }

std::string ms(double v) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

io::Json summary_json(const StudyRecord& s, const std::vector<VariantStats>& stats) {
  io::Json variants = io::Json::array();
  for (const VariantStats& v : stats) {
    io::Json status = io::Json::object();
    for (int k = 0; k < 6; ++k)
      status[std::string(to_string(static_cast<TrialStatus>(k)))] = v.by_status[static_cast<size_t>(k)];
    variants.push_back(
        {{"name", v.name},
         {"controller", v.controller},
         {"trials", v.total},
         {"status", std::move(status)},
         {"end_tip_error_m",
          {{"mean", v.end_error_mean},
           {"std", v.end_error_std},
           {"median", v.end_error_median},
           {"max", v.end_error_max}}},
         {"end_theta1_mean_rad", v.end_theta1_mean},
         {"end_theta2_mean_rad", v.end_theta2_mean},
         {"timings_ms", {{"mm", v.end_mm_ms}, {"inv", v.end_inv_ms}, {"fe", v.end_fe_ms}, {"step", v.mean_step_ms}}},
         {"guard",
          {{"trials", v.guarded_trials},
           {"handed_over_steps", v.handed_over_steps},
           {"steps", v.guarded_steps},
           {"handed_over_share", v.handed_over_share()}}},
         {"samples",
          {{"total", v.samples},
           {"relabelled", v.relabelled},
           {"off_label_share", v.off_label_share},
           {"mean_relative_difference", v.mean_relative_difference}}}});
  }
  const io::Json study = {{"name", s.name},
                          {"source_path", s.source_path},
                          {"content_hash", s.content_hash},
                          {"trials", s.trials},
                          {"seed", s.seed},
                          {"program_version", s.program_version},
                          {"git_revision", s.git_revision},
                          {"host", s.host},
                          {"threads", s.threads},
                          {"shard", optional_text(s.shard)},
                          {"created_at", s.created_at},
                          {"started_at", optional_text(s.started_at)},
                          {"finished_at", optional_text(s.finished_at)}};
  return {{"study", study}, {"variants", std::move(variants)}};
}

void print_text(std::ostream& out, const StudyRecord& s, const std::vector<VariantStats>& stats) {
  out << "study " << s.name << " (" << s.source_path << ")\n"
      << "  content hash " << s.content_hash << ", " << stats.size() << " variant(s) x " << s.trials << " trials, seed "
      << s.seed << (s.shard ? ", shard " + *s.shard : std::string()) << "\n"
      << "  needlesteer " << s.program_version << " (git " << s.git_revision << ") on " << s.host << ", " << s.threads
      << " thread(s)\n"
      << "  created " << s.created_at << ", last run " << s.started_at.value_or("-") << " .. "
      << s.finished_at.value_or("(not finished)") << "\n\n";
  print_variant_table(out, stats);
  out << "\nmean end-of-insertion phase timings (ms per step, done trials)\n";
  size_t w = 7;
  for (const auto& v : stats) w = std::max(w, v.name.size());
  out << "variant" << std::string(w - 7, ' ') << "        MM       Inv        FE      step\n";
  for (const auto& v : stats) {
    out << v.name << std::string(w - v.name.size(), ' ');
    for (double x : {v.end_mm_ms, v.end_inv_ms, v.end_fe_ms, v.mean_step_ms}) {
      const std::string t = ms(x);
      out << std::string(t.size() < 10 ? 10 - t.size() : 0, ' ') << t;
    }
    out << "\n";
  }
  if (std::any_of(stats.begin(), stats.end(), [](const VariantStats& v) { return v.guarded_trials > 0; })) {
    out << "\nout-of-distribution guard (controller.guard): control steps its fallback commanded\n"
        << "variant" << std::string(w - 7, ' ') << "    trials       steps  handed over   share\n";
    for (const auto& v : stats) {
      if (v.guarded_trials == 0) continue;
      char line[128];
      std::snprintf(line, sizeof line, "%10d  %10lld  %11lld  %5.2f%%\n", v.guarded_trials, v.guarded_steps,
                    v.handed_over_steps, 100.0 * v.handed_over_share());
      out << v.name << std::string(w - v.name.size(), ' ') << line;
    }
  }
  if (std::none_of(stats.begin(), stats.end(), [](const VariantStats& v) { return v.relabelled > 0; })) return;
  out << "\nexpert relabelling (dataset.label_with): executed Delta X against the expert's label\n"
      << "variant" << std::string(w - 7, ' ') << "   samples  relabelled  off >10%  mean |exec-label|/|label|\n";
  for (const auto& v : stats) {
    char line[128];
    std::snprintf(line, sizeof line, "%10lld  %10lld  %7.1f%%  %8.3f\n", v.samples, v.relabelled,
                  100.0 * v.off_label_share, v.mean_relative_difference);
    out << v.name << std::string(w - v.name.size(), ' ') << line;
  }
}

struct ResultsArgs {
  std::string db;
  bool json = false;
  std::vector<std::string> compare;  // two variant names, or none
};

const cli::Registrar kRegister{
    "results", 40, [](CLI::App& app, int& result) {
      auto args = std::make_shared<ResultsArgs>();
      auto* cmd = app.add_subcommand("results", "Summarize a results database (studies, variants, errors, timings)");
      cmd->add_option("db", args->db, "results database (.sqlite)")->required();
      cmd->add_flag("--json", args->json, "print JSON instead of tables");
      cmd->add_option("--compare", args->compare, "paired comparison of two variants (by name), A - B")
          ->expected(2)
          ->type_name("VARIANT");
      cmd->callback([args, &result] {
        if (!args->compare.empty() && args->compare[0] == args->compare[1])
          throw CLI::ValidationError("--compare", "A and B must be two different variants");
        ResultsDb db(args->db, ResultsDb::Open::kExisting);
        const auto study = db.study();
        if (!study) throw InputError(args->db, "holds no study yet");
        if (!args->compare.empty()) {
          const auto c = report::compare_variants(db.db(), args->compare[0], args->compare[1]);
          std::cout << (args->json ? report::comparison_json(c) : report::comparison_text(c));
          result = exit_code::kOk;
          return;
        }
        const auto stats = variant_stats(db.db());
        std::ostringstream out;
        if (args->json) out << io::json_text(summary_json(*study, stats), io::JsonLayout::kIndented) << "\n";
        else print_text(out, *study, stats);
        std::cout << out.str();
        result = exit_code::kOk;
      });
    }};

}  // namespace
