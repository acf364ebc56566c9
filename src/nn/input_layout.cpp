#include "nn/input_layout.hpp"
#include "core/layers.hpp"

#include "core/pose.hpp"

namespace needlesteer::nn {
namespace {

const std::vector<std::string> kPaperIn{"x",   "y",   "z",      "rx",     "ry",    "rz",    "e_x",
                                        "e_y", "e_z", "theta1", "theta2", "rcm_x", "rcm_y", "rcm_z"};
const std::vector<std::string> kPaperOut{"dx", "dy", "dz", "drx", "dry", "drz"};
// a: the needle axis at the base (EEF x), b and c: EEF y and z.
const std::vector<std::string> kNeedleIn{"x",     "y",     "z",     "rx",    "ry",      "rz",      "e_p_a",
                                         "e_p_b", "e_p_c", "tip_a", "tip_b", "tip_c",   "aim_a",   "aim_b",
                                         "aim_c", "rcm_a", "rcm_b", "rcm_c", "entry_a", "entry_b", "entry_c"};
const std::vector<std::string> kNeedleRefIn = [] {
  std::vector<std::string> v = kNeedleIn;
  for (const char* n : {"ref_a", "ref_b", "ref_c"}) v.emplace_back(n);
  return v;
}();
const std::vector<std::string> kNeedleOut{"d_a", "d_b", "d_c", "dr_a", "dr_b", "dr_c"};

}  // namespace

std::string_view layout_name(InputLayout layout) {
  switch (layout) {
    case InputLayout::kPaper: return "paper";
    case InputLayout::kNeedleFrame: return "needle-frame";
    case InputLayout::kNeedleFrameRef: return "needle-frame-ref";
  }
  return "?";
}

std::optional<InputLayout> layout_from_name(std::string_view name) {
  if (name == "paper") return InputLayout::kPaper;
  if (name == "needle-frame") return InputLayout::kNeedleFrame;
  if (name == "needle-frame-ref") return InputLayout::kNeedleFrameRef;
  return std::nullopt;
}

int layout_input_size(InputLayout layout) {
  switch (layout) {
    case InputLayout::kPaper: return kPaperInputs;
    case InputLayout::kNeedleFrame: return kNeedleFrameInputs;
    case InputLayout::kNeedleFrameRef: return kNeedleFrameRefInputs;
  }
  return 0;
}

const std::vector<std::string>& layout_input_names(InputLayout layout) {
  switch (layout) {
    case InputLayout::kPaper: return kPaperIn;
    case InputLayout::kNeedleFrame: return kNeedleIn;
    case InputLayout::kNeedleFrameRef: return kNeedleRefIn;
  }
  return kPaperIn;
}

const std::vector<std::string>& layout_output_names(InputLayout layout) {
  return layout == InputLayout::kPaper ? kPaperOut : kNeedleOut;
}

std::optional<InputLayout> layout_of(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs) {
  for (const InputLayout l : kAllLayouts)
    if (inputs == layout_input_names(l) && outputs == layout_output_names(l)) return l;
  return std::nullopt;
}

Eigen::VectorXd layout_input(InputLayout layout, const SampleGeometry& g) {
  Eigen::VectorXd x(layout_input_size(layout));
  layout_input(layout, g, x);
  return x;
}

void layout_input(InputLayout layout, const SampleGeometry& g, Eigen::Ref<Eigen::VectorXd> out) {
  if (layout == InputLayout::kPaper) {
    out = g.paper;
    return;
  }
  const Mat3 Rt = so3_exp(g.paper.segment<3>(3)).transpose();
  const Vec3 base = g.paper.head<3>();
  out.head<kNeedleFrameInputs>() << g.paper.head<6>(), Rt * g.e_p, Rt * g.tip_direction, Rt * g.aim_direction,
      Rt * g.e_rcm, Rt * (g.entry_point - base);
  if (layout == InputLayout::kNeedleFrameRef) out.tail<3>() = Rt * g.target_step;
}

Eigen::Matrix<double, 6, 1> output_to_layout(InputLayout layout, const Eigen::Vector3d& r,
                                             const Eigen::Matrix<double, 6, 1>& delta_world) {
  if (layout == InputLayout::kPaper) return delta_world;
  const Mat3 Rt = so3_exp(r).transpose();
  Vec6 d;
  d << Rt * delta_world.head<3>(), Rt * delta_world.tail<3>();
  return d;
}

Eigen::Matrix<double, 6, 1> output_from_layout(InputLayout layout, const Eigen::Vector3d& r,
                                               const Eigen::Matrix<double, 6, 1>& delta_layout) {
  if (layout == InputLayout::kPaper) return delta_layout;
  const Mat3 R = so3_exp(r);
  Vec6 d;
  d << R * delta_layout.head<3>(), R * delta_layout.tail<3>();
  return d;
}

}  // namespace needlesteer::nn
