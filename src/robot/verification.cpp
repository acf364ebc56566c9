#include "robot/verification.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "robot/robot.hpp"
#include "robot/ur3e_kinematics.hpp"

namespace needlesteer::robot {
namespace {

constexpr double kPi = std::numbers::pi;

Vec6 single_joint(int i, double angle) {
  Vec6 q = Vec6::Zero();
  q[i] = angle;
  return q;
}

Vec6 random_joints(Rng& rng) {
  Vec6 q;
  for (int i = 0; i < 6; ++i) q[i] = rng.uniform(-kPi, kPi);
  return q;
}

double jacobian_fd_error() {
  Rng rng(3);
  const Ur3eKinematics kin(Pose{Vec3(0.0, 0.0, 0.1), Mat3::Identity()});
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const Vec6 q = random_joints(rng);
    const Mat6 J = kin.jacobian(q);
    const Pose x = kin.eef_pose(q);
    const double h = 1e-6;
    for (int i = 0; i < 6; ++i) {
      Vec6 qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const Vec6 fd = (Pose::delta(x, kin.eef_pose(qp)) - Pose::delta(x, kin.eef_pose(qm))) / (2 * h);
      worst = std::max(worst, (fd - J.col(i)).cwiseAbs().maxCoeff());
    }
  }
  return worst;
}

struct IkErrors {
  double position = 0, rotation = 0, branch = 0;
};

IkErrors ik_round_trip() {
  Rng rng(5);
  IkErrors e;
  for (int trial = 0; trial < 200; ++trial) {
    const Vec6 q = random_joints(rng);
    const Pose x = ur3e_flange_pose(q);
    std::array<Vec6, 8> sols;
    const int n = ur3e_ik_all(x, q[5], sols);
    if (n == 0) e.position = 1.0;  // an FK pose is always reachable
    for (int k = 0; k < n; ++k) {
      const Pose y = ur3e_flange_pose(sols[k]);
      e.position = std::max(e.position, (y.p - x.p).norm());
      e.rotation = std::max(e.rotation, so3_log(y.R * x.R.transpose()).norm());
    }
    const auto nearest = ur3e_ik_nearest(x, q);
    e.branch = std::max(e.branch, nearest ? (*nearest - q).cwiseAbs().maxCoeff() : 1.0);
  }
  return e;
}

/// The UR3e's step response delayed by `latency`, overlaid on the one without latency: the
/// shift (s) that makes the two coincide, found on the controller's 2 ms ticks (the position is
/// sampled after every tick, commands every 20 ms as in a trial), and the largest position
/// difference (m) left at that shift. A latency handled in whole 20 ms control periods would
/// show as a shift of the nearest period (and a mismatch), not of the latency itself.
struct LatencyShift {
  double shift = -1.0, mismatch = 1.0;
};

LatencyShift measured_latency_shift(double latency) {
  RobotConfig c;
  c.kind = "ur3e";
  c.ur3e.repeatability = 0.0;
  const double tick = 1.0 / c.ur3e.controller_rate;
  const Pose start{Vec3(0.1, 0.0, 0.2), so3_exp(Vec3(0.0, 1.0, 0.0))};
  Pose target = start;
  target.p.x() += 1e-3;
  auto response = [&](double l) {
    c.ur3e.latency = l;
    auto r = make_robot(c);
    r->reset(start, 1);
    std::vector<Vec3> p;
    for (int k = 0; k < 300; ++k) {  // 0.6 s: the arm is still moving (5 mm/s limit: 0.2 s for 1 mm, then settling)
      if (k % 10 == 0) r->command(target, k * tick);
      r->advance(tick);
      p.push_back(r->actual_pose().p);
    }
    return p;
  };
  const std::vector<Vec3> p0 = response(0.0), pl = response(latency);
  LatencyShift best;
  for (int s = 0; s < 100; ++s) {
    double worst = 0.0;
    for (std::size_t k = 0; k + static_cast<std::size_t>(s) < pl.size(); ++k)
      worst = std::max(worst, (pl[k + static_cast<std::size_t>(s)] - p0[k]).norm());
    if (worst < best.mismatch) best = {s * tick, worst};
  }
  return best;
}

double high_gain_final_error() {
  RobotConfig c;
  c.kind = "ur3e";
  c.ur3e.repeatability = 0.0;
  c.ur3e.latency = 0.0;
  c.ur3e.error_scale = 20.0;
  c.max_linear_speed = 1.0;
  const Pose start{Vec3(0.1, 0.0, 0.2), so3_exp(Vec3(0.0, 1.0, 0.0))};
  Pose target = start;
  target.p += Vec3(4e-3, -3e-3, 2e-3);
  auto r = make_robot(c);
  r->reset(start, 1);
  for (int k = 0; k < 50; ++k) {
    r->command(target, k * 0.02);
    r->advance(0.02);
  }
  return (r->actual_pose().p - target.p).norm();
}

/// Time the ideal robot needs for 5 mm at its default 5 mm/s limit.
double ideal_arrival_time() {
  auto r = make_robot(RobotConfig{});
  const Pose start = Pose::identity();
  Pose target = start;
  target.p.z() = 5e-3;
  r->reset(start, 1);
  for (int k = 0; k < 200; ++k) {
    r->command(target, k * 0.02);
    r->advance(0.02);
    if (r->actual_pose().p == target.p) return r->time();
  }
  return -1.0;
}

}  // namespace

VerificationTable verify_robot() {
  VerificationTable t;
  // Universal Robots' published UR3e DH parameters (m), typed here again rather than taken from
  // the table the FK uses, so a typo there shows.
  constexpr double d1 = 0.15185, a2 = -0.24355, a3 = -0.2132, d4 = 0.13105, d5 = 0.08535, d6 = 0.0921;
  const Vec3 p0 = ur3e_flange_pose(Vec6::Zero()).p;
  t.push_back({"ur3e FK q=0: flange x = a2 + a3 (m, published DH)", a2 + a3, p0.x(), 1e-12});
  t.push_back({"ur3e FK q=0: flange y = -(d4 + d6) (m, published DH)", -(d4 + d6), p0.y(), 1e-12});
  t.push_back({"ur3e FK q=0: flange z = d1 - d5 (m, published DH)", d1 - d5, p0.z(), 1e-12});
  t.push_back({"ur3e FK q1=+90deg: flange x = d4 + d6 (m, published DH)", d4 + d6,
               ur3e_flange_pose(single_joint(0, kPi / 2)).p.x(), 1e-12});
  t.push_back({"ur3e FK q2=-90deg: flange z = d1 - a2 - a3 (m, published DH)", d1 - a2 - a3,
               ur3e_flange_pose(single_joint(1, -kPi / 2)).p.z(), 1e-12});
  t.push_back({"ur3e FK q5=+90deg: flange x = a2 + a3 - d6 (m, published DH)", a2 + a3 - d6,
               ur3e_flange_pose(single_joint(4, kPi / 2)).p.x(), 1e-12});
  t.push_back({"ur3e Jacobian vs central differences of FK (max abs)", 0.0, jacobian_fd_error(), 1e-7});
  const IkErrors ik = ik_round_trip();
  t.push_back({"ur3e IK round trip, 200 poses x 8 branches: position (m)", 0.0, ik.position, 1e-9});
  t.push_back({"ur3e IK round trip, 200 poses x 8 branches: rotation (rad)", 0.0, ik.rotation, 1e-9});
  t.push_back({"ur3e IK nearest branch recovers the joints (rad)", 0.0, ik.branch, 1e-8});
  for (const double latency : {0.04, 0.03}) {  // 2 control periods, and 1.5
    const LatencyShift m = measured_latency_shift(latency);
    const std::string ms = std::to_string(static_cast<int>(latency * 1e3 + 0.5));
    t.push_back({"ur3e latency " + ms + " ms: step responses overlaid, shift (s)", latency, m.shift, 1e-9});
    t.push_back({"ur3e latency " + ms + " ms: step responses overlaid, max |p_l(t + shift) - p_0(t)| (m)", 0.0,
                 m.mismatch, 1e-12});
  }
  t.push_back({"ur3e high gains, no latency: final position error (m)", 0.0, high_gain_final_error(), 1e-7});
  t.push_back({"ideal robot: 5 mm at 5 mm/s arrives after (s)", 1.0, ideal_arrival_time(), 1e-9});
  return t;
}

}  // namespace needlesteer::robot
