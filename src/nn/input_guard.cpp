#include "nn/input_guard.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "core/error.hpp"

namespace needlesteer::nn {

double InputGuard::score(const Eigen::Ref<const Eigen::VectorXd>& z) const {
  const GuardVector u = z - mean;
  GuardVector w(u.size());
  w.noalias() = whitening.triangularView<Eigen::Lower>() * u;
  return w.norm() / threshold;
}

InputGuard calibrate_guard(const StandardizedRows& train, const StandardizedRows& validation,
                           const GuardCalibration& c) {
  const Eigen::Index n = train.cols();
  if (n < 1 || n > 32) throw InputError("guard", "a guard takes 1 to 32 inputs, got " + std::to_string(n));
  if (validation.cols() != n)
    throw InputError("guard", "the validation rows have another width than the training rows");
  if (train.rows() <= n || validation.rows() < 1)
    throw InputError("guard", "calibrating a guard of " + std::to_string(n) + " inputs needs more than " +
                                  std::to_string(n) + " training rows and one validation row (got " +
                                  std::to_string(train.rows()) + " and " + std::to_string(validation.rows()) + ")");
  if (!(c.quantile > 0.0 && c.quantile <= 1.0)) throw InputError("guard.quantile", "must be in (0, 1]");
  if (!(c.margin > 0.0)) throw InputError("guard.margin", "must be > 0");
  if (!(c.ridge > 0.0)) throw InputError("guard.ridge", "must be > 0");
  InputGuard g;
  g.quantile = c.quantile;
  g.margin = c.margin;
  g.ridge = c.ridge;
  g.train_rows = train.rows();
  g.validation_rows = validation.rows();
  // Mean and covariance in double, in blocks of rows (the float matrix is not copied whole).
  g.mean = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd scatter = Eigen::MatrixXd::Zero(n, n);
  constexpr Eigen::Index kBlock = 4096;
  for (Eigen::Index r = 0; r < train.rows(); r += kBlock) {
    const Eigen::Index k = std::min(kBlock, train.rows() - r);
    g.mean += train.middleRows(r, k).cast<double>().colwise().sum().transpose();
  }
  g.mean /= static_cast<double>(train.rows());
  for (Eigen::Index r = 0; r < train.rows(); r += kBlock) {
    const Eigen::Index k = std::min(kBlock, train.rows() - r);
    const Eigen::MatrixXd centred = train.middleRows(r, k).cast<double>().rowwise() - g.mean.transpose();
    scatter.selfadjointView<Eigen::Lower>().rankUpdate(centred.transpose());
  }
  Eigen::MatrixXd cov = scatter.selfadjointView<Eigen::Lower>();
  cov /= static_cast<double>(train.rows());
  cov.diagonal().array() += c.ridge;
  const Eigen::LLT<Eigen::MatrixXd> llt(cov);
  if (llt.info() != Eigen::Success) throw NumericalError("guard: the training inputs' covariance is not positive");
  g.whitening = llt.matrixL().solve(Eigen::MatrixXd::Identity(n, n));
  g.whitening.triangularView<Eigen::StrictlyUpper>().setZero();

  std::vector<double> d(static_cast<std::size_t>(validation.rows()));
  g.threshold = 1.0;
  for (Eigen::Index r = 0; r < validation.rows(); ++r)
    d[static_cast<std::size_t>(r)] = g.score(validation.row(r).transpose().cast<double>());
  const auto at = static_cast<std::size_t>(std::ceil(c.quantile * static_cast<double>(d.size()))) - 1;
  const auto k = std::min(at, d.size() - 1);
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(k), d.end());
  g.threshold = c.margin * d[k];
  if (!(g.threshold > 0.0 && std::isfinite(g.threshold)))
    throw NumericalError("guard: the validation distances give no positive threshold");
  return g;
}

}  // namespace needlesteer::nn
