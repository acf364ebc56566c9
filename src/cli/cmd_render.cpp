// needlesteer render DB --trial N [--variant V] [--view xy|xz|yz] [--out PNG] [--frames DIR]:
// one stored insertion drawn as the paper's Fig. 7 (tissue outline, needle at several instants,
// trajectory, target, scale bar). --frames writes a numbered PNG per stored needle shape instead
// of a video (the build links no OpenCV videoio); e.g. `ffmpeg -i DIR/frame_%04d.png out.mp4`.
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "report/insertion_view.hpp"

namespace {

using namespace needlesteer;
using namespace needlesteer::cli;  // and through it every layer (core/layers.hpp)

struct RenderArgs {
  std::string db;
  report::RenderOptions opt;
  std::string out, frames;
};

const cli::Registrar kRegister{
    "render", 61, [](CLI::App& app, int& result) {
      auto args = std::make_shared<RenderArgs>();
      auto* cmd = app.add_subcommand(
          "render", "Draw one stored insertion (tissue, needle at several instants, trajectory, target)");
      cmd->add_option("db", args->db, "results database (.sqlite)")->required();
      cmd->add_option("--trial", args->opt.trial, "trial index")->required();
      cmd->add_option("--variant", args->opt.variant, "variant name (default: the study's first variant)");
      cmd->add_option("--view", args->opt.view, "projection plane: xy, xz or yz")->capture_default_str();
      cmd->add_option("--instants", args->opt.instants, "needle shapes drawn in the still image")
          ->capture_default_str();
      cmd->add_option("--out", args->out, "PNG to write (default: <study>_<variant>_trial<N>_<view>.png)");
      cmd->add_option("--frames", args->frames,
                      "also write one PNG per stored needle shape into DIR (frame_0000.png, ...): a frame "
                      "sequence instead of a video, since OpenCV videoio is not linked; join them with ffmpeg");
      cmd->callback([args, &result] {
        args->opt.out = args->out;
        args->opt.frames_dir = args->frames;
        const auto rep = report::render_insertion(args->db, args->opt);
        for (const auto& m : rep.messages) std::cerr << "render: " << m << "\n";
        std::cerr << "wrote " << rep.written.front().string();
        if (rep.written.size() > 1) std::cerr << " and " << rep.written.size() - 1 << " frames in " << args->frames;
        std::cerr << "\n";
        result = exit_code::kOk;
      });
    }};

}  // namespace
