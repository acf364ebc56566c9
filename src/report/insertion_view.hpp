#pragma once
#include "core/layers.hpp"
// `needlesteer render`: one stored insertion drawn as the paper's Fig. 7 and Fig. 10 show it: the
// tissue at rest (the box of tissue.mesh; a Gmsh mesh or the liver phantom rebuilt from the
// stored study, each body's silhouette: liver and skin), the needle at several instants (shape table), the
// path of the virtual target (step.target_*) and the tip, and the trial's target, projected on
// a coordinate plane, with a scale bar in mm. Optionally a numbered PNG frame per stored shape
// (a video without OpenCV's videoio: `ffmpeg -i frame_%04d.png` makes one).
#include <filesystem>
#include <string>
#include <vector>

namespace needlesteer::report {

struct RenderOptions {
  int trial = 0;                     // trial.trial_index
  std::string variant;               // variant name; empty: the study's first variant
  std::string view = "xz";           // xy | xz | yz: horizontal and vertical world axes
  std::filesystem::path out;         // PNG; empty: "<study>_<variant>_trial<N>_<view>.png"
  std::filesystem::path frames_dir;  // empty: no frames
  int instants = 6;                  // needle shapes drawn in the still image
  int width = 1600, height = 1000;   // px
};

struct RenderReport {
  std::vector<std::filesystem::path> written;
  std::vector<std::string> messages;  // what could not be drawn, and why
};

/// Throws InputError for a database, variant, trial or view that does not exist, or a trial
/// with nothing stored to draw.
RenderReport render_insertion(const std::filesystem::path& database, const RenderOptions& options);

}  // namespace needlesteer::report
