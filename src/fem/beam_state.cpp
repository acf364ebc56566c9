#include "fem/beam_state.hpp"
#include "core/layers.hpp"

#include "core/error.hpp"
#include "fem/beam_element.hpp"

namespace needlesteer::fem {

BeamState make_rest_state(const BeamModel& model, const Pose& base) {
  BeamState s;
  s.base = base;
  const int n = model.nodes();
  s.x.resize(n);
  s.R.assign(n, base.R);
  for (int i = 0; i < n; ++i) s.x[i] = base.apply(Vec3(model.abscissa(i), 0.0, 0.0));
  s.v = Eigen::VectorXd::Zero(model.dofs());
  s.frames.resize(model.elements());
  update_frames(model, s);
  return s;
}

void update_frames(const BeamModel& model, BeamState& s) {
  NS_CHECK(static_cast<int>(s.x.size()) == model.nodes() && static_cast<int>(s.R.size()) == model.nodes(),
           "beam state does not match its model");
  s.frames.resize(model.elements());
  for (int e = 0; e < model.elements(); ++e)
    s.frames[e] = element_frame(s.x[e], s.R[e], s.x[e + 1], s.R[e + 1], model.element_length());
}

void place_base_rigidly(const BeamModel& model, BeamState& s, const Pose& base) {
  const Pose move = base * s.base.inverse();  // world -> world rigid motion
  for (int i = 0; i < model.nodes(); ++i) {
    s.x[i] = move.apply(s.x[i]);
    s.R[i] = move.R * s.R[i];
    s.v.segment<3>(6 * i) = move.R * s.v.segment<3>(6 * i).eval();
    s.v.segment<3>(6 * i + 3) = move.R * s.v.segment<3>(6 * i + 3).eval();
  }
  s.base = base;
  s.x[0] = base.p;
  s.R[0] = base.R;
  update_frames(model, s);
}

void apply_displacement(const BeamModel& model, BeamState& s, const Eigen::Ref<const Eigen::VectorXd>& dq) {
  NS_CHECK(dq.size() == model.dofs(), "displacement increment has the wrong size");
  for (int i = 0; i < model.nodes(); ++i) {
    s.x[i] += dq.segment<3>(6 * i);
    s.R[i] = so3_exp(dq.segment<3>(6 * i + 3)) * s.R[i];
  }
  s.base = Pose{s.x[0], s.R[0]};
  update_frames(model, s);
}

}  // namespace needlesteer::fem
