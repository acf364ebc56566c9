#include "learn/split.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace needlesteer::learn {
namespace {

constexpr std::uint64_t kSplitStream = 102;  // Rng stream of the split (see dataset.cpp)

// (x - mean) / scale per row, as float32.
RowMatrixXf standardize(const Eigen::MatrixXd& rows, const nn::StandardScaler& s) {
  const Eigen::RowVectorXd mean = s.mean.transpose();
  const Eigen::RowVectorXd inv = s.scale.cwiseInverse().transpose();
  return ((rows.rowwise() - mean).array().rowwise() * inv.array()).cast<float>().matrix();
}

}  // namespace

std::vector<Part> split_insertions(std::size_t n, const SplitConfig& f, std::uint64_t seed) {
  const auto count = [n](double fraction) {
    return std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(fraction * static_cast<double>(n))));
  };
  const std::size_t n_val = count(f.validation), n_test = count(f.test);
  if (n < n_val + n_test + 1)
    throw InputError("data.split", std::to_string(n) +
                                       " insertion(s) are too few to split into train, validation "
                                       "and test (each needs at least one)");
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  Rng rng = Rng::for_trial(seed, kSplitStream, 0);
  for (std::size_t i = n; i > 1; --i) std::swap(order[i - 1], order[static_cast<std::size_t>(rng.next_u64() % i)]);
  std::vector<Part> parts(n, Part::kTrain);
  for (std::size_t i = 0; i < n_val; ++i) parts[order[i]] = Part::kValidation;
  for (std::size_t i = n_val; i < n_val + n_test; ++i) parts[order[i]] = Part::kTest;
  return parts;
}

PreparedData prepare_data(const Dataset& d, const SplitConfig& fractions, std::uint64_t seed,
                          const std::optional<Scalers>& scalers) {
  const std::vector<Part> of_insertion = split_insertions(d.insertions.size(), fractions, seed);
  PreparedData out;
  for (const Part p : of_insertion) ++out.insertions[static_cast<std::size_t>(p)];
  std::array<std::vector<Eigen::Index>, kParts> rows;
  for (std::size_t r = 0; r < d.insertion_of.size(); ++r)
    rows[static_cast<std::size_t>(of_insertion[static_cast<std::size_t>(d.insertion_of[r])])].push_back(
        static_cast<Eigen::Index>(r));
  std::array<Eigen::MatrixXd, kParts> in, target;
  for (std::size_t p = 0; p < kParts; ++p) {
    in[p] = d.inputs(rows[p], Eigen::all);
    target[p] = d.outputs(rows[p], Eigen::all);
  }
  if (scalers) {
    out.input_scaler = scalers->input;
    out.output_scaler = scalers->output;
  } else {
    out.input_scaler = nn::StandardScaler::fit(in[0]);
    out.output_scaler = nn::StandardScaler::fit(target[0]);
  }
  for (std::size_t p = 0; p < kParts; ++p) {
    out.parts[p].inputs = standardize(in[p], out.input_scaler);
    out.parts[p].outputs = standardize(target[p], out.output_scaler);
  }
  return out;
}

}  // namespace needlesteer::learn
