// Beam model: section properties, element matrices, input checks, Timoshenko shear deflection.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "fem/beam_forces.hpp"
#include "fem/beam_model.hpp"
#include "fem/beam_static.hpp"

namespace needlesteer::fem {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(BeamModel, SolidAndHollowSections) {
  NeedleConfig c;
  const BeamModel solid(c);
  const double r = c.outer_radius;
  EXPECT_NEAR(solid.section().area, kPi * r * r, 1e-15);
  EXPECT_NEAR(solid.section().inertia, kPi * std::pow(r, 4) / 4, 1e-20);
  EXPECT_NEAR(solid.section().shear_area / solid.section().area, 6 * 1.3 / (7 + 6 * 0.3), 1e-12);  // Cowper
  c.inner_radius = 0.5 * r;
  const BeamModel tube(c);
  EXPECT_NEAR(tube.section().area, kPi * 0.75 * r * r, 1e-15);
  EXPECT_NEAR(tube.section().inertia, kPi * (1 - 1.0 / 16) * std::pow(r, 4) / 4, 1e-20);
  EXPECT_EQ(solid.free_dofs(), 72);
  EXPECT_NEAR(solid.element_length(), 0.15 / 12, 1e-15);
}

TEST(BeamModel, RejectsBadInput) {
  NeedleConfig c;
  c.inner_radius = c.outer_radius;
  EXPECT_THROW(BeamModel{c}, InputError);
  c = NeedleConfig{};
  c.beam = "rubber";
  EXPECT_THROW(BeamModel{c}, InputError);
  c = NeedleConfig{};
  c.nodes = 1;
  EXPECT_THROW(BeamModel{c}, InputError);
  c = NeedleConfig{};
  c.mass = "heavy";
  EXPECT_THROW(BeamModel{c}, InputError);
}

TEST(BeamModel, LocalMatricesAreSymmetricAndStiffnessHasRigidModes) {
  for (const char* theory : {"euler-bernoulli", "timoshenko"}) {
    NeedleConfig c;
    c.beam = theory;
    const BeamModel m(c);
    const Mat12& K = m.local_stiffness();
    EXPECT_LT((K - K.transpose()).norm(), 1e-12 * K.norm());
    EXPECT_LT((m.local_mass() - m.local_mass().transpose()).norm(), 1e-12 * m.local_mass().norm());
    const double l = m.element_length();
    Vec12 rot_z = Vec12::Zero();  // small rigid rotation about z: u_y,b = l, theta_z = 1
    rot_z(5) = rot_z(11) = 1.0;
    rot_z(7) = l;
    Vec12 trans = Vec12::Zero();
    trans << 1, 2, 3, 0, 0, 0, 1, 2, 3, 0, 0, 0;
    EXPECT_LT((K * rot_z).norm(), 1e-9 * K.norm());
    EXPECT_LT((K * trans).norm(), 1e-9 * K.norm());
    // Total translational mass of an element is rho A l.
    EXPECT_NEAR(m.local_mass()(0, 0) + m.local_mass()(0, 6) + m.local_mass()(6, 0) + m.local_mass()(6, 6),
                m.density() * m.section().area * l, 1e-12);
  }
}

TEST(BeamModel, TimoshenkoCantileverAddsShearDeflection) {
  NeedleConfig c;
  c.beam = "timoshenko";
  c.length = 0.01;  // short and thick: shear matters
  c.outer_radius = 2e-3;
  const BeamModel m(c);
  const double EI = m.bending_stiffness(), L = m.length(), P = 1e-4 * EI / (L * L);
  BeamState s = make_rest_state(m, Pose{});
  Eigen::VectorXd load = Eigen::VectorXd::Zero(m.dofs());
  load(m.dofs() - 5) = P;
  ASSERT_TRUE(solve_static(m, s, load).converged);
  const double bending = P * L * L * L / (3 * EI), shear = P * L / (m.shear_modulus() * m.section().shear_area);
  ASSERT_GT(shear, 0.05 * bending);  // the check is non-trivial
  EXPECT_NEAR(s.tip().y(), bending + shear, 1e-6 * (bending + shear));
}

TEST(BeamModel, LumpedAndConsistentMassCarryTheTotalMass) {
  for (const char* kind : {"lumped", "consistent"}) {
    NeedleConfig c;
    c.mass = kind;
    const BeamModel m(c);
    const BeamState s = make_rest_state(m, Pose{Vec3::Zero(), so3_exp(Vec3(0.2, 0.4, -0.1))});
    Eigen::MatrixXd M;
    beam_mass(m, s, M);
    Eigen::VectorXd ux = Eigen::VectorXd::Zero(m.dofs());
    for (int i = 0; i < m.nodes(); ++i) ux(6 * i) = 1.0;
    EXPECT_NEAR(ux.dot(M * ux), m.density() * m.section().area * m.length(), 1e-9 * m.density() * m.section().area);
    EXPECT_LT((M - M.transpose()).norm(), 1e-12 * M.norm());
  }
}

}  // namespace
}  // namespace needlesteer::fem
