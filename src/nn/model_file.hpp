#pragma once
#include "core/layers.hpp"
// The model file (.nsmodel, schema/model_format.md): architecture, input/output layout, both
// StandardScalers, weights and provenance in one file. Written by `needlesteer train`, read by
// the fcn / rfcn controllers. No libtorch here: the controllers run a plain Eigen forward pass.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "nn/input_guard.hpp"
#include "nn/input_layout.hpp"

namespace needlesteer::nn {

/// The newest format this program reads and writes: 2 adds the input guard. A file without a
/// guard is written as version 1, so every program that reads models reads it.
inline constexpr std::uint32_t kModelFormatVersion = 2;
inline constexpr int kModelInputs = kPaperInputs;  // the paper's layout: EEF pose (6) + T (8), eq. 11-12
inline constexpr int kModelOutputs = 6;            // Delta X, eq. 13

/// fcn: ReLU layers of `hidden` widths then a linear output; rfcn: an input layer of `width` +
/// ReLU, `blocks` residual blocks x = relu(x + fc2(relu(fc1(x)))), a linear output.
enum class NetworkKind { kFcn, kRfcn };

/// "fcn", "rfcn": the spelling of the model file, the training file and controller.kind.
std::string_view network_kind_name(NetworkKind kind);

struct Architecture {
  NetworkKind kind = NetworkKind::kFcn;
  int input_size = kModelInputs;
  int output_size = kModelOutputs;
  std::vector<int> hidden{512, 512, 512};  // fcn
  int width = 256;                         // rfcn
  int blocks = 3;                          // rfcn
};

/// z = (x - mean) / scale (scikit-learn's StandardScaler; a zero scale is stored as 1).
struct StandardScaler {
  Eigen::VectorXd mean, scale;
  /// Fits on the rows of `data` (n x d): mean and population standard deviation (ddof 0).
  static StandardScaler fit(const Eigen::MatrixXd& data);
  Eigen::VectorXd transform(const Eigen::VectorXd& x) const;
  Eigen::VectorXd inverse(const Eigen::VectorXd& z) const;
};

/// Row-major float32 matrices / vectors keyed by PyTorch state_dict names
/// (hidden.0.weight [out x in], hidden.0.bias [out], ..., out.weight, out.bias).
using Weights = std::map<std::string, Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

struct ModelFile {
  Architecture arch;
  std::vector<std::string> inputs;   // names: one layout's (nn/input_layout.hpp; default: paper)
  std::vector<std::string> outputs;  // names: the same layout's
  StandardScaler input_scaler, output_scaler;
  Weights weights;                     // biases are (n x 1) matrices
  std::optional<InputGuard> guard;     // controller.guard's score (format version 2); none: version 1
  std::string provenance_json = "{}";  // a JSON object (commands, training run, datasets, revision)
  std::string payload_hash;            // FNV-1a 64 of the payload as 16 hex digits (set by read/write)
};

const std::vector<std::string>& default_input_names();  // the paper layout's
const std::vector<std::string>& default_output_names();
/// The layout the model's input and output names are (InputError when they are none).
InputLayout model_layout(const ModelFile& model);

/// The tensor names and shapes an architecture needs, in file order (without the scalers).
std::vector<std::pair<std::string, std::vector<int>>> expected_tensors(const Architecture& arch);

/// Reads and checks a model file. Throws InputError(path, what is wrong): missing, truncated,
/// not a model file, newer format, hash mismatch, unknown architecture, input size not a
/// layout's (14, 21 or 24), output size != 6, names that are no layout, a missing tensor or one of
/// the wrong shape, a guard of another size than the input or one in a version-1 file.
ModelFile read_model_file(const std::filesystem::path& path);
/// Writes atomically (a temporary file renamed); sets model.payload_hash. Checks the tensors
/// against the architecture first (InputError).
void write_model_file(const std::filesystem::path& path, ModelFile& model);

}  // namespace needlesteer::nn
