#include "fem/tissue_state.hpp"
#include "core/layers.hpp"

#include "core/error.hpp"

namespace needlesteer::fem {

TissueState TissueState::at_rest(const TissueModel& model) {
  TissueState s;
  s.x = model.rest_positions();
  s.v = Eigen::VectorXd::Zero(model.num_dofs());
  s.rotations.assign(model.num_tets(), Mat3::Identity());
  s.set_fixed_motion(model, Pose::identity());
  return s;
}

void TissueState::set_fixed_motion(const TissueModel& model, const Pose& pose) {
  const auto& fixed = model.fixed_nodes();
  fixed_target.resize(3 * fixed.size());
  for (std::size_t k = 0; k < fixed.size(); ++k)
    fixed_target.segment<3>(3 * k) = pose.apply(model.rest_positions().segment<3>(3 * fixed[k]));
}

void TissueState::set_fixed_targets(const Eigen::VectorXd& targets) {
  NS_CHECK(targets.size() == fixed_target.size(), "TissueState::set_fixed_targets: size != 3 * fixed nodes");
  fixed_target = targets;
}

}  // namespace needlesteer::fem
