// needlesteer figures DB... [--out DIR] [--only NAME,...]: the paper's figures and tables (Fig. 8,
// 9, 11, Tables I, II, the mismatch and steerability figures of swept studies, and the mesh convergence
// figure of studies/convergence_gel.yaml) from stored runs, never
// re-simulated. Several databases (one per study) combine into one set; variants are matched by controller name.
// Messages go to stderr; the exit code is non-zero only when nothing could be drawn.
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "report/figure_set.hpp"

namespace {

using namespace needlesteer;
using namespace needlesteer::cli;  // and through it every layer (core/layers.hpp)

struct FiguresArgs {
  std::vector<std::string> dbs;
  std::string out = "results/figures";
  std::vector<std::string> only;
};

const cli::Registrar kRegister{
    "figures", 60, [](CLI::App& app, int& result) {
      auto args = std::make_shared<FiguresArgs>();
      auto* cmd = app.add_subcommand(
          "figures",
          "Draw the paper's figures and tables from results databases: fig8 (error vs time per gel "
          "scenario), fig9 (end-of-insertion box plots), fig11 (liver), table1 (training), table2 "
          "(phase timings), mismatch (end error vs the controller's model / the world) and steerability (end "
          "error vs curvature per stiffness) from swept studies, convergence (difference to the finest mesh vs "
          "element size, studies/convergence_gel.yaml). PNG + CSV of the plotted data; tables as Markdown + CSV.");
      cmd->add_option("db", args->dbs, "results databases (.sqlite), one per study")->required();
      cmd->add_option("--out", args->out, "output folder")->capture_default_str();
      cmd->add_option("--only", args->only,
                      "comma-separated subset: fig8,fig9,fig11,table1,table2,mismatch,steerability,convergence")
          ->delimiter(',');
      cmd->callback([args, &result] {
        report::FigureOptions opt;
        opt.out_dir = args->out;
        opt.only.insert(args->only.begin(), args->only.end());
        const auto rep = report::make_figures({args->dbs.begin(), args->dbs.end()}, opt);
        for (const auto& m : rep.messages) std::cerr << "figures: " << m << "\n";
        for (const auto& f : rep.written) std::cerr << "wrote " << f.string() << "\n";
        if (rep.drawn == 0) std::cerr << "figures: nothing could be drawn\n";
        result = rep.drawn > 0 ? exit_code::kOk : exit_code::kRuntimeFailure;
      });
    }};

}  // namespace
