#pragma once
#include "core/layers.hpp"
// The out-of-distribution guard of a learned controller (controller.guard): how far the
// network's input is from the data it was trained on. The training inputs, standardized as the
// network sees them (z, the model's input scaler), are split into K clusters (k-means); each
// cluster k has its mean mu_k and covariance (plus a ridge), L_k L_k^T, and W_k = L_k^-1. The
// distance of an input is the smallest Mahalanobis distance to a cluster,
//   d(z) = min_k |W_k (z - mu_k)|,
// and the score d / threshold is 1 at the threshold, calibrated on the validation split: the
// distance a quantile of its rows stay under, times a margin. One Gaussian over all of it would
// be blind inside its hull: the dataset's insertions from the face normal end millimetres off,
// so one covariance takes a millimetre error along the trajectory for normal; clusters keep the
// regimes apart. The model file stores it (schema/model_format.md, format version 2).
#include <cstdint>

#include <Eigen/Core>

namespace needlesteer::nn {

/// Vectors of up to 32 entries without heap allocation (the layouts have 14, 21 or 24 inputs).
using GuardVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 32, 1>;

struct InputGuard {
  Eigen::MatrixXd means;      // K x n_in: mu_k, standardized units
  Eigen::MatrixXd whitening;  // (K n_in) x n_in: rows [k n_in, (k + 1) n_in) are W_k, lower triangular
  double threshold = 1.0;     // the distance of score 1
  // How it was calibrated (kept in the file's header).
  double quantile = 0.999;  // of the validation rows' distances
  double margin = 1.5;      // threshold = margin x that quantile
  double ridge = 1e-6;      // added to each covariance's diagonal (standardized units)
  std::int64_t train_rows = 0, validation_rows = 0;

  int size() const { return static_cast<int>(means.cols()); }
  int components() const { return static_cast<int>(means.rows()); }
  /// min_k |W_k (z - mu_k)| for a standardized input z (size() values). Allocation-free.
  double distance(const Eigen::Ref<const Eigen::VectorXd>& z) const;
  /// distance(z) / threshold.
  double score(const Eigen::Ref<const Eigen::VectorXd>& z) const { return distance(z) / threshold; }
};

struct GuardCalibration {
  double quantile = 0.999;
  double margin = 1.5;
  double ridge = 1e-6;
  int components = 16;      // K, at most (a cluster with fewer rows than inputs is dropped)
  int kmeans_rows = 65536;  // the k-means runs on a seeded subset of this many training rows
  int kmeans_iterations = 25;
  std::uint64_t seed = 1;
};

/// Rows of standardized inputs (float32, as the training parts hold them).
using StandardizedRows = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Fits the clusters on `train` and the threshold on `validation` (InputError when either has
/// too few rows, or the parameters are out of range). Deterministic for equal inputs and seed.
InputGuard calibrate_guard(const StandardizedRows& train, const StandardizedRows& validation,
                           const GuardCalibration& calibration);

}  // namespace needlesteer::nn
