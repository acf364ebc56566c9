#pragma once
#include "core/layers.hpp"
// Co-rotational elastic forces and stiffness of a whole tissue body (see tet_element.hpp).
// Sign convention: f is the internal elastic force on the nodes (N); K = -df/dx (N/m),
// positive semi-definite.
#include <Eigen/Core>
#include <vector>

#include "fem/tissue_model.hpp"

namespace needlesteer::fem {

/// Polar rotation of every element at node positions x ((3n) m) into R (resized once).
/// NumericalError naming the element when one is inverted (det F <= 0) or x is not finite.
void update_rotations(const TissueModel& model, const Eigen::VectorXd& x, std::vector<Mat3>& R);

/// Internal elastic force f(x) ((3n) N) for rotations R (from update_rotations(x)).
void internal_force(const TissueModel& model, const Eigen::VectorXd& x, const std::vector<Mat3>& R, Eigen::VectorXd& f);

/// y = K(R) w ((3n) N for w (3n) m), element by element (no matrix).
void stiffness_multiply(const TissueModel& model, const std::vector<Mat3>& R, const Eigen::VectorXd& w,
                        Eigen::VectorXd& y);

/// Fills K ((3n x 3n), from model.full_pattern().make_matrix()) with K(R) in place.
void assemble_stiffness(const TissueModel& model, const std::vector<Mat3>& R, SparseMatrix& K);

/// Fills A ((3 n_free) square, from model.free_pattern().make_matrix()) with
/// mass_scale * M + stiffness_scale * K(R) restricted to the free DOFs, in place.
void assemble_free_system(const TissueModel& model, const std::vector<Mat3>& R, double mass_scale,
                          double stiffness_scale, SparseMatrix& A);

/// The scales of one body's block of A = mass M_b + stiffness K_b (each body its own damping).
struct BodyScales {
  double mass = 1.0;
  double stiffness = 1.0;
};
/// As above with body b's block scaled by scales[b] (scales.size() == model.num_bodies()).
void assemble_free_system(const TissueModel& model, const std::vector<Mat3>& R, const std::vector<BodyScales>& scales,
                          SparseMatrix& A);

/// Lumped gravity load M g ((3n) N) for g (m/s^2).
Eigen::VectorXd gravity_force(const TissueModel& model, const Vec3& g);

/// Elastic strain energy sum_e 1/2 u_e^T K0 u_e, u_e = R^T x_e - X_e (J).
double strain_energy(const TissueModel& model, const Eigen::VectorXd& x, const std::vector<Mat3>& R);

}  // namespace needlesteer::fem
