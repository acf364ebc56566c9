#include "control/learned_controller.hpp"

#include "core/error.hpp"

namespace needlesteer {

LearnedController::LearnedController(std::string kind, const nn::ModelFile& model, const ControllerSetup& setup)
    : kind_(std::move(kind)), net_(model), robot_(setup.robot), dt_(setup.dt) {
  if (model.arch.kind != kind_)
    throw InputError("controller.model", "the model is an " + model.arch.kind + " network, controller.kind is " + kind_);
}

Vec6 LearnedController::command(const ControlContext& ctx) {
  Eigen::Matrix<double, 14, 1> input;
  input << ctx.eef.to_vector(), ctx.objectives.vector();
  Vec6 delta = net_.predict(input);
  const Vec3 roll_axis = ctx.eef.R.col(0);
  delta.tail<3>() -= delta.tail<3>().dot(roll_axis) * roll_axis;
  return limit_increment(delta, robot_, dt_);
}

}  // namespace needlesteer
