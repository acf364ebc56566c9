#pragma once
#include "core/layers.hpp"
// `needlesteer train --import MODULE.pt`: weights trained elsewhere (PyTorch, saved with
// torch.jit.save) brought in through TorchScript. No torch includes here (see torch_trainer.hpp).
#include <filesystem>
#include <optional>

#include "learn/split.hpp"
#include "nn/model_file.hpp"

namespace needlesteer::learn {

struct ImportedModule {
  nn::Weights weights;                       // float32, nn::Weights layout
  std::optional<Scalers> scalers;            // the module's input_mean/input_scale/output_mean/output_scale
  std::optional<RowMatrixXf> probe_outputs;  // its forward() on the probe inputs, when it has one
};

/// Loads a TorchScript module and checks its parameters against `arch` (schema/model_format.md
/// names and shapes; floating dtypes are converted to float32). Throws InputError naming the
/// file and the missing, extra or misshaped tensor, for a file that is not a TorchScript module,
/// for some but not all four scaler buffers (or ones of the wrong size or a scale <= 0), and
/// for a forward() that fails on `probe_inputs` (n x 14, standardized) or returns another shape.
ImportedModule import_torchscript(const std::filesystem::path& path, const nn::Architecture& arch,
                                  const RowMatrixXf& probe_inputs);

/// "fcn [512, 512, 512]" / "rfcn width 256, 3 blocks" (for messages).
std::string describe_architecture(const nn::Architecture& arch);

}  // namespace needlesteer::learn
