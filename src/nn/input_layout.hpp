#pragma once
#include "core/layers.hpp"
// What the network sees and says: the input and output layouts of a model (schema/model_format.md).
//  - paper (14 -> 6): the EEF pose and T of eq. 11-12 in, Delta X of eq. 13 out, world frame. The
//    paper's choice; theta_1 and theta_2 are angles without a direction, and the small errors
//    the controller must correct are small differences of large absolute coordinates.
//  - needle-frame (21 -> 6): the EEF pose, then e_p, the tip direction t, the aim direction o
//    (the trajectory tangent or the pursuit point, as theta_1 uses), e_rcm and the entry point
//    relative to the base, all as vectors in the EEF frame (R^T v); Delta X in the EEF frame too.
//    The misalignment's direction is an input (t against o), and a correction learned on one
//    path holds on a path turned by any rotation.
//  - needle-frame-ref (24 -> 6): needle-frame and then the virtual target's motion over the
//    coming period (target at t + dt minus target at t, in the EEF frame): the reference's
//    feed-forward, which the inverse controllers have (they aim at t + dt). Without it the
//    network cannot tell a target that slides on from one that has stopped at the path's end.
// Both are computed from one SampleGeometry, which the dataset stores per sample and the
// learned controllers build at every step, so training and steering see the same numbers.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace needlesteer::nn {

enum class InputLayout { kPaper, kNeedleFrame, kNeedleFrameRef };

inline constexpr int kPaperInputs = 14;
inline constexpr int kNeedleFrameInputs = 21;
inline constexpr int kNeedleFrameRefInputs = 24;
inline constexpr int kLayoutOutputs = 6;

/// One control step as the controllers see it (world frame, m and rad).
struct SampleGeometry {
  Eigen::Matrix<double, 14, 1> paper = Eigen::Matrix<double, 14, 1>::Zero();  // EEF pose (6), T (8)
  Eigen::Vector3d e_p = Eigen::Vector3d::Zero();                              // target - tip
  Eigen::Vector3d e_rcm = Eigen::Vector3d::Zero();                            // entry - closest shaft point
  Eigen::Vector3d tip_direction = Eigen::Vector3d::UnitX();                   // t (unit)
  Eigen::Vector3d aim_direction = Eigen::Vector3d::UnitX();                   // o (unit)
  Eigen::Vector3d entry_point = Eigen::Vector3d::Zero();                      // the current entry point
  Eigen::Vector3d target_step = Eigen::Vector3d::Zero();                      // target(t + dt) - target(t)
};

/// Every layout, in the order of the enum.
inline constexpr InputLayout kAllLayouts[] = {InputLayout::kPaper, InputLayout::kNeedleFrame,
                                              InputLayout::kNeedleFrameRef};

std::string_view layout_name(InputLayout layout);  // "paper", "needle-frame", "needle-frame-ref"
std::optional<InputLayout> layout_from_name(std::string_view name);
int layout_input_size(InputLayout layout);
const std::vector<std::string>& layout_input_names(InputLayout layout);
const std::vector<std::string>& layout_output_names(InputLayout layout);
/// The layout whose input and output names these are, if any.
std::optional<InputLayout> layout_of(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs);

/// The network's input (layout_input_size values) for one step.
Eigen::VectorXd layout_input(InputLayout layout, const SampleGeometry& g);
/// The same into `out` (sized layout_input_size): no allocation, for the controllers' step.
void layout_input(InputLayout layout, const SampleGeometry& g, Eigen::Ref<Eigen::VectorXd> out);
/// Delta X (world) in the layout's output frame, for a sample taken at EEF rotation vector `r`.
Eigen::Matrix<double, 6, 1> output_to_layout(InputLayout layout, const Eigen::Vector3d& r,
                                             const Eigen::Matrix<double, 6, 1>& delta_world);
/// Inverse of output_to_layout: the world Delta X of a network output.
Eigen::Matrix<double, 6, 1> output_from_layout(InputLayout layout, const Eigen::Vector3d& r,
                                               const Eigen::Matrix<double, 6, 1>& delta_layout);

}  // namespace needlesteer::nn
