#include "fem/beam_forces.hpp"
#include "core/layers.hpp"

#include "core/error.hpp"
#include "fem/beam_element.hpp"

namespace needlesteer::fem {
namespace {

ElementJacobians jacobians_of(const BeamState& s, int e) { return element_jacobians(s.frames[e], s.R[e], s.R[e + 1]); }

// Element force at its nodes displaced by p (12, world increments), frames recomputed exactly.
Vec12 perturbed_element_force(const BeamModel& model, const BeamState& s, int e, const Vec12& p) {
  const Vec3 xa = s.x[e] + p.segment<3>(0), xb = s.x[e + 1] + p.segment<3>(6);
  const Mat3 Ra = so3_exp(p.segment<3>(3)) * s.R[e], Rb = so3_exp(p.segment<3>(9)) * s.R[e + 1];
  const ElementFrame f = element_frame(xa, Ra, xb, Rb, model.element_length());
  return element_force(model, f, element_jacobians(f, Ra, Rb));
}

}  // namespace

double beam_elastic_energy(const BeamModel& model, const BeamState& s) {
  double E = 0;
  for (int e = 0; e < model.elements(); ++e) {
    const auto d = deformation(s.frames[e], model.element_length());
    E += 0.5 * d.dot(model.deformational_stiffness() * d);
  }
  return E;
}

void beam_internal_force(const BeamModel& model, const BeamState& s, Eigen::VectorXd& f) {
  f.setZero(model.dofs());
  for (int e = 0; e < model.elements(); ++e)
    f.segment<12>(6 * e) += element_force(model, s.frames[e], jacobians_of(s, e));
}

void beam_stiffness(const BeamModel& model, const BeamState& s, BeamTangent kind, Eigen::MatrixXd& K) {
  K.setZero(model.dofs(), model.dofs());
  const Mat7& Kd = model.deformational_stiffness();
  for (int e = 0; e < model.elements(); ++e) {
    if (kind == BeamTangent::kMaterial) {
      const Mat7x12 B = jacobians_of(s, e).B;
      K.block<12, 12>(6 * e, 6 * e) += B.transpose() * Kd * B;
      continue;
    }
    // Central differences of the exact element force: error O(h^2), roundoff ~ eps |f| / h.
    const double ht = 1e-6 * model.element_length(), hr = 1e-6;
    Mat12 Ke;
    for (int j = 0; j < 12; ++j) {
      const double h = (j % 6) < 3 ? ht : hr;
      Vec12 p = Vec12::Zero();
      p(j) = h;
      const Vec12 fp = perturbed_element_force(model, s, e, p);
      const Vec12 fm = perturbed_element_force(model, s, e, -p);
      Ke.col(j) = -(fp - fm) / (2.0 * h);
    }
    K.block<12, 12>(6 * e, 6 * e) += Ke;
  }
}

void beam_mass(const BeamModel& model, const BeamState& s, Eigen::MatrixXd& M) {
  M.setZero(model.dofs(), model.dofs());
  const double l0 = model.element_length(), rho = model.density();
  const BeamSection& sec = model.section();
  if (model.mass_kind() == BeamMassKind::kLumped) {
    // Half of each element to each of its nodes; rotational inertia about the node frame axes.
    const Vec3 inertia(rho * sec.polar_inertia * 0.5 * l0, rho * sec.inertia * 0.5 * l0, rho * sec.inertia * 0.5 * l0);
    const double m = rho * sec.area * 0.5 * l0;
    for (int e = 0; e < model.elements(); ++e) {
      for (int k = e; k <= e + 1; ++k) {
        M.block<3, 3>(6 * k, 6 * k).diagonal().array() += m;
        M.block<3, 3>(6 * k + 3, 6 * k + 3) += s.R[k] * inertia.asDiagonal() * s.R[k].transpose();
      }
    }
    return;
  }
  for (int e = 0; e < model.elements(); ++e) {
    Mat12 T = Mat12::Zero();  // element frame -> world, per 3-block
    for (int b = 0; b < 4; ++b) T.block<3, 3>(3 * b, 3 * b) = s.frames[e].R;
    M.block<12, 12>(6 * e, 6 * e) += T * model.local_mass() * T.transpose();
  }
}

Vec6 base_wrench(const BeamModel& model, const BeamState& s) {
  const ElementJacobians j = jacobians_of(s, 0);
  const Vec12 f = element_force(model, s.frames[0], j);
  return -f.head<6>();
}

}  // namespace needlesteer::fem
