#pragma once
#include "core/layers.hpp"
// fcn / rfcn (the paper's learned inverse model, III.B): Delta X = f(EEF pose, T) by a network
// trained on an expert's insertions (`needlesteer train`), in place of the inverse-FE step.
// The input is built exactly as the dataset's samples are (control/insertion_trial.cpp: the EEF
// pose at the start of the step as position + rotation vector, T as the controller sees it, and
// for the needle-frame layout the geometry T comes from; nn/input_layout.hpp);
// the output goes through the inverse controllers' limits: the needle's roll is held (its
// component about the base axis removed: no objective sees it, the experts never command it)
// and the increment is clamped to the robot's speed limits over one period.
#include <memory>
#include <optional>
#include <string>

#include "control/controller.hpp"
#include "nn/mlp.hpp"

namespace needlesteer::control {

class LearnedController final : public Controller {
 public:
  /// `kind` is fcn or rfcn and must be the model's architecture (InputError otherwise).
  LearnedController(std::string kind, const nn::ModelFile& model, const ControllerSetup& setup);
  std::string_view name() const override { return kind_; }
  Vec6 command(const ControlContext& ctx) override;
  bool reads_prepared_step() const override { return false; }
  /// The guard's score of this step's network input (the model file's guard; InvariantError
  /// without one). Allocation-free.
  double guard_score(const ControlContext& ctx);

 private:
  const nn::SampleGeometry& observe(const ControlContext& ctx);  // builds input_
  std::string kind_;
  nn::InputLayout layout_;
  nn::InverseModel net_;
  Eigen::VectorXd input_;  // the layout's input, reused every step
  nn::SampleGeometry geometry_;
  std::optional<nn::InputGuard> guard_;
  Eigen::VectorXd input_mean_, input_scale_, standardized_;
  RobotConfig robot_;
  double dt_;
};

}  // namespace needlesteer::control
