#pragma once
#include "core/layers.hpp"
// The out-of-distribution guard of a learned controller (controller.guard): how far the
// network's input is from the data it was trained on. In the standardized layout z (the model's
// input scaler), d(z) = |W (z - mu)| is the Mahalanobis distance to the training split (mu its
// mean, W = L^-1 with L L^T its covariance plus a ridge), and the score d / threshold is 1 at the
// threshold, which is calibrated on the validation split: the distance that a quantile of its
// rows stay under, times a margin. Training rows score about sqrt(n_in) / threshold (0.3-0.5);
// an input with a component the training data never varied, or varied otherwise, scores high.
// The model file stores it (schema/model_format.md, format version 2).
#include <cstdint>

#include <Eigen/Core>

namespace needlesteer::nn {

/// Vectors of up to 32 entries without heap allocation (the layouts have 14, 21 or 24 inputs).
using GuardVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 32, 1>;

struct InputGuard {
  Eigen::VectorXd mean;       // mu (n_in), standardized units
  Eigen::MatrixXd whitening;  // W (n_in x n_in), lower triangular: d = |W (z - mu)|
  double threshold = 1.0;     // the distance of score 1
  // How it was calibrated (kept in the file's header).
  double quantile = 0.999;  // of the validation rows' distances
  double margin = 1.5;      // threshold = margin x that quantile
  double ridge = 1e-6;      // added to the covariance's diagonal (standardized units)
  std::int64_t train_rows = 0, validation_rows = 0;

  int size() const { return static_cast<int>(mean.size()); }
  /// d(z) / threshold for a standardized input z (size() values). Allocation-free.
  double score(const Eigen::Ref<const Eigen::VectorXd>& z) const;
};

struct GuardCalibration {
  double quantile = 0.999;
  double margin = 1.5;
  double ridge = 1e-6;
};

/// Rows of standardized inputs (float32, as the training parts hold them).
using StandardizedRows = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Fits mu and W on `train` and the threshold on `validation` (InputError when either has fewer
/// rows than inputs + 1, or the parameters are out of range).
InputGuard calibrate_guard(const StandardizedRows& train, const StandardizedRows& validation,
                           const GuardCalibration& calibration);

}  // namespace needlesteer::nn
