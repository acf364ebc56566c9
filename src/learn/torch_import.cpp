// TorchScript import: the second (and last) libtorch translation unit of learn/.
#include "learn/torch_import.hpp"
#include "core/layers.hpp"

#include <torch/script.h>

#include <cstring>
#include <map>

#include "core/error.hpp"
#include "io/key_suggestion.hpp"

namespace needlesteer::learn {
namespace {

std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

std::string shape_text(const std::vector<std::int64_t>& shape) {
  std::vector<std::string> parts;
  for (const auto d : shape) parts.push_back(std::to_string(d));
  return "[" + join(parts) + "]";
}

const char* const kScalerNames[] = {"input_mean", "input_scale", "output_mean", "output_scale"};

Eigen::VectorXd to_vector(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kFloat64).contiguous();
  Eigen::VectorXd v(c.numel());
  std::memcpy(v.data(), c.data_ptr<double>(), sizeof(double) * static_cast<std::size_t>(c.numel()));
  return v;
}

std::optional<Scalers> read_scalers(const torch::jit::Module& m, int inputs, const std::string& where) {
  std::map<std::string, torch::Tensor> found;
  for (const auto& b : m.named_buffers(false))
    for (const char* name : kScalerNames)
      if (b.name == name) found[name] = b.value;
  if (found.empty()) return std::nullopt;
  if (found.size() != 4)
    throw InputError(where, "the module has " + std::to_string(found.size()) +
                                " of the 4 scaler buffers "
                                "(input_mean, input_scale, output_mean, output_scale); give all four or none");
  Scalers s;
  const auto get = [&](const char* name, std::int64_t size) {
    const torch::Tensor& t = found[name];
    if (!t.is_floating_point() || t.dim() != 1 || t.size(0) != size)
      throw InputError(where, std::string("buffer '") + name + "' has shape " + shape_text(t.sizes().vec()) +
                                  "; expected a float64 [" + std::to_string(size) + "]");
    return to_vector(t);
  };
  s.input.mean = get("input_mean", inputs);
  s.input.scale = get("input_scale", inputs);
  s.output.mean = get("output_mean", nn::kModelOutputs);
  s.output.scale = get("output_scale", nn::kModelOutputs);
  for (const Eigen::VectorXd* scale : {&s.input.scale, &s.output.scale})
    if (!scale->allFinite() || (scale->array() <= 0).any())
      throw InputError(where, "a scaler buffer (input_scale or output_scale) holds a scale <= 0 or not finite");
  if (!s.input.mean.allFinite() || !s.output.mean.allFinite())
    throw InputError(where, "a scaler buffer (input_mean or output_mean) is not finite");
  return s;
}

}  // namespace

std::string describe_architecture(const nn::Architecture& a) {
  if (a.kind == nn::NetworkKind::kRfcn)
    return "rfcn width " + std::to_string(a.width) + ", " + std::to_string(a.blocks) + " blocks";
  std::vector<std::string> w;
  for (const int h : a.hidden) w.push_back(std::to_string(h));
  return std::string(nn::network_kind_name(a.kind)).append(" [").append(join(w)).append("]");
}

ImportedModule import_torchscript(const std::filesystem::path& path, const nn::Architecture& arch,
                                  const RowMatrixXf& probe_inputs) {
  const std::string where = path.string();
  if (!std::filesystem::is_regular_file(path)) throw InputError(where, "no such TorchScript module");
  // Said here, not left to libtorch's zip reader, whose message for it is about a central directory.
  if (std::error_code ec; std::filesystem::file_size(path, ec) == 0 && !ec)
    throw InputError(where, "is empty (0 bytes), not a TorchScript module (torch.jit.save)");
  torch::jit::Module module;
  try {
    module = torch::jit::load(path.string(), torch::kCPU);
  } catch (const std::exception& e) {
    throw InputError(where, "not a TorchScript module (torch.jit.save): " + first_line(e.what()));
  }
  const std::string net = "network: " + describe_architecture(arch);

  std::map<std::string, torch::Tensor> params;
  for (const auto& p : module.named_parameters(true)) params[p.name] = p.value;
  ImportedModule out;
  for (const auto& [name, shape] : nn::expected_tensors(arch)) {
    const std::vector<std::int64_t> want(shape.begin(), shape.end());
    const auto it = params.find(name);
    if (it == params.end())
      throw InputError(where, "no tensor '" + name + "' " + shape_text(want) + ", which " + net + " needs");
    const torch::Tensor& t = it->second;
    if (t.sizes().vec() != want)
      throw InputError(where, "tensor '" + name + "' has shape " + shape_text(t.sizes().vec()) + "; " + net +
                                  " needs " + shape_text(want));
    if (!t.is_floating_point())
      throw InputError(where, "tensor '" + name + "' is not floating point (" + std::string(t.dtype().name()) + ")");
    const torch::Tensor c = t.detach().to(torch::kFloat32).contiguous();
    nn::Weights::mapped_type m(want[0], want.size() > 1 ? want[1] : 1);
    std::memcpy(m.data(), c.data_ptr<float>(), sizeof(float) * static_cast<std::size_t>(c.numel()));
    out.weights[name] = std::move(m);
    params.erase(it);
  }
  if (!params.empty())
    throw InputError(where, "unexpected tensor '" + params.begin()->first + "' " +
                                shape_text(params.begin()->second.sizes().vec()) + ": not part of " + net);
  out.scalers = read_scalers(module, arch.input_size, where);

  if (module.find_method("forward")) {
    module.eval();
    const torch::Tensor z = torch::from_blob(const_cast<float*>(probe_inputs.data()),
                                             {probe_inputs.rows(), probe_inputs.cols()}, torch::kFloat32);
    torch::Tensor y;
    try {
      torch::NoGradGuard no_grad;
      y = module.forward({z}).toTensor();
    } catch (const std::exception& e) {
      throw InputError(where, "the module's forward() failed on a float32 batch [" +
                                  std::to_string(probe_inputs.rows()) + ", " + std::to_string(probe_inputs.cols()) +
                                  "]: " + first_line(e.what()));
    }
    if (y.dim() != 2 || y.size(0) != probe_inputs.rows() || y.size(1) != nn::kModelOutputs)
      throw InputError(where, "the module's forward() returned shape " + shape_text(y.sizes().vec()) + "; expected [" +
                                  std::to_string(probe_inputs.rows()) + ", 6]");
    const torch::Tensor c = y.detach().to(torch::kFloat32).contiguous();
    RowMatrixXf r(c.size(0), c.size(1));
    std::memcpy(r.data(), c.data_ptr<float>(), sizeof(float) * static_cast<std::size_t>(c.numel()));
    out.probe_outputs = std::move(r);
  }
  return out;
}

}  // namespace needlesteer::learn
