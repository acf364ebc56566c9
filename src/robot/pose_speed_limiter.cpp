#include "robot/pose_speed_limiter.hpp"
#include "core/layers.hpp"

namespace needlesteer::robot {

Pose step_towards(const Pose& from, const Pose& to, double max_step_p, double max_step_r) {
  Pose out = to;
  const Vec3 dp = to.p - from.p;
  const double np = dp.norm();
  if (np > max_step_p) out.p = from.p + dp * (max_step_p / np);
  const Vec3 dr = so3_log(to.R * from.R.transpose());
  const double nr = dr.norm();
  if (nr > max_step_r) out.R = so3_exp(dr * (max_step_r / nr)) * from.R;
  return out;
}

}  // namespace needlesteer::robot
