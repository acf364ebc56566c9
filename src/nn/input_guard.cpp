#include "nn/input_guard.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace needlesteer::nn {
namespace {

using RowsD = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Index of the nearest centre (Euclidean) of row `x`.
Eigen::Index nearest(const RowsD& centres, const Eigen::Ref<const Eigen::RowVectorXd>& x) {
  Eigen::Index best = 0;
  (centres.rowwise() - x).rowwise().squaredNorm().minCoeff(&best);
  return best;
}

// k-means++ seeding, then Lloyd iterations, on `rows` (seeded, deterministic).
RowsD kmeans(const RowsD& rows, int k, int iterations, Rng& rng) {
  const Eigen::Index n = rows.rows();
  RowsD c(k, rows.cols());
  c.row(0) = rows.row(static_cast<Eigen::Index>(rng.next_u64() % static_cast<std::uint64_t>(n)));
  Eigen::VectorXd d2 = (rows.rowwise() - c.row(0)).rowwise().squaredNorm();
  for (int j = 1; j < k; ++j) {
    const double total = d2.sum();
    Eigen::Index pick = 0;
    if (total > 0.0) {
      double u = rng.uniform() * total;
      for (pick = 0; pick < n - 1 && u >= d2[pick]; ++pick) u -= d2[pick];
    }
    c.row(j) = rows.row(pick);
    d2 = d2.cwiseMin((rows.rowwise() - c.row(j)).rowwise().squaredNorm());
  }
  std::vector<Eigen::Index> of(static_cast<std::size_t>(n));
  for (int it = 0; it < iterations; ++it) {
    for (Eigen::Index r = 0; r < n; ++r) of[static_cast<std::size_t>(r)] = nearest(c, rows.row(r));
    RowsD sum = RowsD::Zero(k, rows.cols());
    Eigen::VectorXd count = Eigen::VectorXd::Zero(k);
    for (Eigen::Index r = 0; r < n; ++r) {
      sum.row(of[static_cast<std::size_t>(r)]) += rows.row(r);
      count[of[static_cast<std::size_t>(r)]] += 1.0;
    }
    for (int j = 0; j < k; ++j)
      if (count[j] > 0.0) c.row(j) = sum.row(j) / count[j];  // an empty cluster keeps its centre
  }
  return c;
}

}  // namespace

double InputGuard::distance(const Eigen::Ref<const Eigen::VectorXd>& z) const {
  const Eigen::Index n = means.cols();
  double best = std::numeric_limits<double>::infinity();
  GuardVector u(n), w(n);
  for (Eigen::Index k = 0; k < means.rows(); ++k) {
    u = z - means.row(k).transpose();
    w.noalias() = whitening.block(k * n, 0, n, n).triangularView<Eigen::Lower>() * u;
    best = std::min(best, w.squaredNorm());
  }
  return std::sqrt(best);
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
  if (c.components < 1) throw InputError("guard.components", "must be >= 1");
  if (c.kmeans_rows < 1 || c.kmeans_iterations < 0) throw InputError("guard", "bad k-means settings");

  // The clusters, on a seeded subset of the training rows.
  Rng rng(c.seed);
  const Eigen::Index m = std::min<Eigen::Index>(train.rows(), c.kmeans_rows);
  RowsD subset(m, n);
  for (Eigen::Index r = 0; r < m; ++r) {
    const auto at =
        m == train.rows() ? r : static_cast<Eigen::Index>(rng.next_u64() % static_cast<std::uint64_t>(train.rows()));
    subset.row(r) = train.row(at).cast<double>();
  }
  const int k = static_cast<int>(std::min<Eigen::Index>(c.components, m));
  const RowsD centres = kmeans(subset, k, c.kmeans_iterations, rng);

  // Every training row to its nearest centre; each cluster's mean and covariance.
  std::vector<Eigen::VectorXd> sum(static_cast<std::size_t>(k), Eigen::VectorXd::Zero(n));
  std::vector<Eigen::MatrixXd> outer(static_cast<std::size_t>(k), Eigen::MatrixXd::Zero(n, n));
  std::vector<double> count(static_cast<std::size_t>(k), 0.0);
  Eigen::RowVectorXd x(n);
  for (Eigen::Index r = 0; r < train.rows(); ++r) {
    x = train.row(r).cast<double>();
    const auto j = static_cast<std::size_t>(nearest(centres, x));
    sum[j] += x.transpose();
    outer[j].selfadjointView<Eigen::Lower>().rankUpdate(x.transpose());
    count[j] += 1.0;
  }
  std::vector<Eigen::VectorXd> mu;
  std::vector<Eigen::MatrixXd> w;
  for (std::size_t j = 0; j < static_cast<std::size_t>(k); ++j) {
    if (count[j] <= static_cast<double>(n)) continue;  // too few rows for a covariance
    const Eigen::VectorXd mean = sum[j] / count[j];
    Eigen::MatrixXd cov = outer[j].selfadjointView<Eigen::Lower>();
    cov = cov / count[j] - mean * mean.transpose();
    cov.diagonal().array() += c.ridge;
    const Eigen::LLT<Eigen::MatrixXd> llt(cov);
    if (llt.info() != Eigen::Success) continue;  // (round-off on a degenerate cluster)
    Eigen::MatrixXd wj = llt.matrixL().solve(Eigen::MatrixXd::Identity(n, n));
    wj.triangularView<Eigen::StrictlyUpper>().setZero();
    mu.push_back(mean);
    w.push_back(std::move(wj));
  }
  if (mu.empty()) throw NumericalError("guard: no cluster of the training inputs has a positive covariance");
  InputGuard g;
  g.quantile = c.quantile;
  g.margin = c.margin;
  g.ridge = c.ridge;
  g.train_rows = train.rows();
  g.validation_rows = validation.rows();
  g.means.resize(static_cast<Eigen::Index>(mu.size()), n);
  g.whitening.resize(static_cast<Eigen::Index>(mu.size()) * n, n);
  for (std::size_t j = 0; j < mu.size(); ++j) {
    g.means.row(static_cast<Eigen::Index>(j)) = mu[j].transpose();
    g.whitening.block(static_cast<Eigen::Index>(j) * n, 0, n, n) = w[j];
  }

  std::vector<double> d(static_cast<std::size_t>(validation.rows()));
  Eigen::VectorXd z(n);
  for (Eigen::Index r = 0; r < validation.rows(); ++r) {
    z = validation.row(r).transpose().cast<double>();
    d[static_cast<std::size_t>(r)] = g.distance(z);
  }
  const auto at = static_cast<std::size_t>(std::ceil(c.quantile * static_cast<double>(d.size()))) - 1;
  const auto q = std::min(at, d.size() - 1);
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(q), d.end());
  g.threshold = c.margin * d[q];
  if (!(g.threshold > 0.0 && std::isfinite(g.threshold)))
    throw NumericalError("guard: the validation distances give no positive threshold");
  return g;
}

}  // namespace needlesteer::nn
