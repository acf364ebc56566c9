#include "control/learned_controller.hpp"
#include "core/layers.hpp"

#include "core/error.hpp"

namespace needlesteer::control {

LearnedController::LearnedController(std::string kind, const nn::ModelFile& model, const ControllerSetup& setup)
    : kind_(std::move(kind)),
      layout_(nn::model_layout(model)),
      net_(model),
      input_(nn::layout_input_size(layout_)),
      guard_(model.guard),
      input_mean_(model.input_scaler.mean),
      input_scale_(model.input_scaler.scale),
      standardized_(input_.size()),
      robot_(setup.robot),
      dt_(setup.dt) {
  if (nn::network_kind_name(model.arch.kind) != kind_)
    throw InputError("controller.model", "the model is an " + std::string(nn::network_kind_name(model.arch.kind)) +
                                             " network, controller.kind is " + kind_);
}

const nn::SampleGeometry& LearnedController::observe(const ControlContext& ctx) {
  nn::SampleGeometry& g = geometry_;  // as control/insertion_trial.cpp stores a sample
  g.e_p = ctx.objectives.e_p;
  g.e_rcm = ctx.objectives.e_rcm;
  g.tip_direction = ctx.tip_direction;
  g.aim_direction = ctx.aim_direction;
  g.entry_point = ctx.entry_point;
  g.target_step = ctx.target_step;
  g.paper << ctx.eef.to_vector(), ctx.objectives.vector();
  nn::layout_input(layout_, g, input_);
  return g;
}

double LearnedController::guard_score(const ControlContext& ctx) {
  NS_CHECK(guard_.has_value(), "guard_score: the model has no guard");
  observe(ctx);
  standardized_ = (input_ - input_mean_).cwiseQuotient(input_scale_);
  return guard_->score(standardized_);
}

Vec6 LearnedController::command(const ControlContext& ctx) {
  const nn::SampleGeometry& g = observe(ctx);
  Vec6 delta = nn::output_from_layout(layout_, g.paper.segment<3>(3), net_.predict(input_));
  const Vec3 roll_axis = ctx.eef.R.col(0);
  delta.tail<3>() -= delta.tail<3>().dot(roll_axis) * roll_axis;
  return limit_increment(delta, robot_, dt_);
}

}  // namespace needlesteer::control
