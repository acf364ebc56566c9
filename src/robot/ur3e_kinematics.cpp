#include "robot/ur3e_kinematics.hpp"
#include "core/layers.hpp"

#include <cmath>
#include <limits>

namespace needlesteer::robot {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// atan2 result wrapped into (-pi, pi].
double wrap_pi(double a) {
  a = std::remainder(a, kTwoPi);
  return a <= -std::numbers::pi ? a + kTwoPi : a;
}

/// acos of a value that may exceed [-1, 1] by round-off; nullopt when truly out of range.
std::optional<double> safe_acos(double c) {
  constexpr double kSlack = 1e-10;
  if (!(std::abs(c) <= 1.0 + kSlack)) return std::nullopt;
  return std::acos(std::clamp(c, -1.0, 1.0));
}

}  // namespace

Pose ur3e_dh_transform(int joint, double q) {
  const double ct = std::cos(q), st = std::sin(q);
  const double ca = std::cos(ur3e::kAlpha[joint]), sa = std::sin(ur3e::kAlpha[joint]);
  const double a = ur3e::kA[joint], d = ur3e::kD[joint];
  Pose T;
  T.R << ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca;
  T.p << a * ct, a * st, d;
  return T;
}

void ur3e_frames(const Vec6& q, Ur3eFrames& frames) {
  frames[0] = Pose::identity();
  for (int i = 0; i < 6; ++i) frames[i + 1] = frames[i] * ur3e_dh_transform(i, q[i]);
}

Pose ur3e_flange_pose(const Vec6& q) {
  Ur3eFrames f;
  ur3e_frames(q, f);
  return f[6];
}

Mat6 ur3e_point_jacobian(const Ur3eFrames& frames, const Vec3& point, int n_joints) {
  Mat6 J = Mat6::Zero();
  for (int i = 0; i < n_joints; ++i) {
    const Vec3 z = frames[i].R.col(2);  // axis of joint i+1
    J.block<3, 1>(0, i) = z.cross(point - frames[i].p);
    J.block<3, 1>(3, i) = z;
  }
  return J;
}

int ur3e_ik_all(const Pose& flange, double q6_singular, std::array<Vec6, 8>& solutions) {
  using namespace ur3e;
  const Vec3& p = flange.p;
  const Vec3 X = flange.R.col(0), Y = flange.R.col(1), Z = flange.R.col(2);
  // Wrist centre (frame 5 origin): its offset along joint 2's axis z1 = (s1, -c1, 0) is d4.
  const Vec3 p5 = p - kD[5] * Z;
  const double rho = std::hypot(p5.x(), p5.y());
  if (!(rho >= std::abs(kD[3]))) return 0;
  const double phi = std::atan2(p5.y(), p5.x());
  const double as = std::asin(std::clamp(kD[3] / rho, -1.0, 1.0));
  int n = 0;
  for (const double q1 : {wrap_pi(phi + as), wrap_pi(phi + std::numbers::pi - as)}) {
    const double s1 = std::sin(q1), c1 = std::cos(q1);
    // Height of the flange along z1: p . z1 = d4 + d6 cos q5.
    const auto acos5 = safe_acos((p.x() * s1 - p.y() * c1 - kD[3]) / kD[5]);
    if (!acos5) continue;
    for (const double q5 : {*acos5, -*acos5}) {
      const double s5 = std::sin(q5);
      // z1 in flange coordinates is (s5 c6, -s5 s6, c5).
      const double xz = X.x() * s1 - X.y() * c1, yz = Y.x() * s1 - Y.y() * c1;
      const double q6 = std::abs(s5) < 1e-10 ? q6_singular : std::atan2(-yz / s5, xz / s5);
      // Planar 3R arm (joints 2..4) in frame 1: T14 = T01^-1 T06 (T45 T56)^-1.
      const Pose T45 = ur3e_dh_transform(4, q5), T56 = ur3e_dh_transform(5, q6);
      const Pose T14 = ur3e_dh_transform(0, q1).inverse() * flange * (T45 * T56).inverse();
      const double px = T14.p.x(), py = T14.p.y();
      const auto acos3 = safe_acos((px * px + py * py - kA[1] * kA[1] - kA[2] * kA[2]) / (2.0 * kA[1] * kA[2]));
      if (!acos3) continue;
      for (const double q3 : {*acos3, -*acos3}) {
        const double q2 = std::atan2(py, px) - std::atan2(kA[2] * std::sin(q3), kA[1] + kA[2] * std::cos(q3));
        const double q234 = std::atan2(T14.R(1, 0), T14.R(0, 0));
        Vec6& s = solutions[n++];
        s << q1, wrap_pi(q2), q3, wrap_pi(q234 - q2 - q3), q5, wrap_pi(q6);
      }
    }
  }
  return n;
}

std::optional<Vec6> ur3e_ik_nearest(const Pose& flange, const Vec6& q_ref) {
  std::array<Vec6, 8> sols;
  const int n = ur3e_ik_all(flange, q_ref[5], sols);
  std::optional<Vec6> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    Vec6 q = sols[k];
    bool ok = true;
    for (int i = 0; i < 6 && ok; ++i) {
      // Representative of q_i (mod 2 pi) nearest the reference; else the next one inside.
      double c = q_ref[i] + std::remainder(q[i] - q_ref[i], kTwoPi);
      const double lim = ur3e::kMaxJointPosition[i] + 1e-12;
      if (c > lim) c -= kTwoPi;
      if (c < -lim) c += kTwoPi;
      ok = std::abs(c) <= lim;
      q[i] = c;
    }
    if (!ok) continue;
    const double d = (q - q_ref).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = q;
    }
  }
  return best;
}

Mat6 Ur3eKinematics::jacobian(const Vec6& q) const {
  Ur3eFrames f;
  ur3e_frames(q, f);
  return ur3e_point_jacobian(f, eef_pose(f).p);
}

bool ur3e_within_limits(const Vec6& q) {
  for (int i = 0; i < 6; ++i)
    if (!(std::abs(q[i]) <= ur3e::kMaxJointPosition[i])) return false;
  return true;
}

}  // namespace needlesteer::robot
