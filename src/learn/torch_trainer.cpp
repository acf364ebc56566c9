// The one training translation unit with libtorch in it (see torch_trainer.hpp).
#include "learn/torch_trainer.hpp"
#include "core/layers.hpp"

#include <dlfcn.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/error.hpp"

namespace needlesteer::learn {
namespace {

struct Net : torch::nn::Module {
  virtual torch::Tensor forward(torch::Tensor x) = 0;
};

// fcn: x -> relu(hidden.K(x)) ... -> out(x)
struct Fcn final : Net {
  torch::nn::ModuleList hidden;
  torch::nn::Linear out{nullptr};
  Fcn(const std::vector<int>& widths, int n_in, int n_out) {
    hidden = register_module("hidden", torch::nn::ModuleList());
    std::int64_t prev = n_in;
    for (const int w : widths) {
      hidden->push_back(torch::nn::Linear(prev, w));
      prev = w;
    }
    out = register_module("out", torch::nn::Linear(prev, n_out));
  }
  torch::Tensor forward(torch::Tensor x) override {
    for (const auto& layer : *hidden) x = torch::relu(layer->as<torch::nn::Linear>()->forward(x));
    return out->forward(x);
  }
};

// rfcn block: x -> relu(x + fc2(relu(fc1(x))))
struct Block final : torch::nn::Module {
  torch::nn::Linear fc1{nullptr}, fc2{nullptr};
  explicit Block(int w) {
    fc1 = register_module("fc1", torch::nn::Linear(w, w));
    fc2 = register_module("fc2", torch::nn::Linear(w, w));
  }
  torch::Tensor forward(const torch::Tensor& x) { return torch::relu(x + fc2->forward(torch::relu(fc1->forward(x)))); }
};

struct Rfcn final : Net {
  torch::nn::Linear inp{nullptr}, out{nullptr};
  torch::nn::ModuleList blocks;
  Rfcn(int width, int n_blocks, int n_in, int n_out) {
    inp = register_module("inp", torch::nn::Linear(n_in, width));
    blocks = register_module("blocks", torch::nn::ModuleList());
    for (int b = 0; b < n_blocks; ++b) blocks->push_back(std::make_shared<Block>(width));
    out = register_module("out", torch::nn::Linear(width, n_out));
  }
  torch::Tensor forward(torch::Tensor x) override {
    x = torch::relu(inp->forward(x));
    for (const auto& b : *blocks) x = b->as<Block>()->forward(x);
    return out->forward(x);
  }
};

std::shared_ptr<Net> make_net(const nn::Architecture& a) {
  if (a.kind == nn::NetworkKind::kFcn) return std::make_shared<Fcn>(a.hidden, a.input_size, a.output_size);
  return std::make_shared<Rfcn>(a.width, a.blocks, a.input_size, a.output_size);
}

torch::Tensor to_tensor(const RowMatrixXf& m) {
  // from_blob borrows; clone owns (the matrix may go away).
  return torch::from_blob(const_cast<float*>(m.data()), {m.rows(), m.cols()}, torch::kFloat32).clone();
}

RowMatrixXf to_matrix(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kFloat32).contiguous();
  RowMatrixXf m(c.size(0), c.dim() > 1 ? c.size(1) : 1);
  std::memcpy(m.data(), c.data_ptr<float>(), sizeof(float) * static_cast<std::size_t>(c.numel()));
  return m;
}

// Debian's libtorch runs its matrix products in OpenBLAS (pthreads), whose thread pool
// torch::set_num_threads does not reach: set it too, so `threads` bounds all of training. Looked
// up at run time: another BLAS may be installed as libblas.so.3.
void set_blas_threads(int n) {
  using Fn = void (*)(int);
  if (void* p = dlsym(RTLD_DEFAULT, "openblas_set_num_threads")) reinterpret_cast<Fn>(p)(n);
}

// Rows per evaluation chunk: bounds the activations' memory (rows x widest layer floats).
constexpr std::int64_t kEvalChunk = 16384;

}  // namespace

struct TensorSet::Impl {
  torch::Tensor inputs, outputs;
};

TensorSet::TensorSet(const RowMatrixXf& inputs, const RowMatrixXf& outputs) : impl_(std::make_unique<Impl>()) {
  NS_CHECK(inputs.rows() == outputs.rows(), "TensorSet: inputs and outputs differ in rows");
  impl_->inputs = to_tensor(inputs);
  impl_->outputs = to_tensor(outputs);
}
TensorSet::~TensorSet() = default;
TensorSet::TensorSet(TensorSet&&) noexcept = default;
TensorSet& TensorSet::operator=(TensorSet&&) noexcept = default;
std::int64_t TensorSet::rows() const { return impl_->inputs.size(0); }

struct TorchTrainer::Impl {
  std::shared_ptr<Net> net;
  std::unique_ptr<torch::optim::Adam> adam;
  int batch_size = 256;
};

TorchTrainer::TorchTrainer(const nn::Architecture& arch, const TrainerOptions& options)
    : impl_(std::make_unique<Impl>()) {
  NS_CHECK(options.threads >= 1 && options.batch_size >= 1, "TorchTrainer: threads and batch size must be >= 1");
  torch::set_num_threads(options.threads);
  set_blas_threads(options.threads);
  torch::manual_seed(options.seed);
  impl_->net = make_net(arch);
  impl_->adam = std::make_unique<torch::optim::Adam>(
      impl_->net->parameters(), torch::optim::AdamOptions(options.learning_rate).weight_decay(options.weight_decay));
  impl_->batch_size = options.batch_size;
}

TorchTrainer::~TorchTrainer() = default;

void TorchTrainer::set_learning_rate(double rate) {
  for (auto& group : impl_->adam->param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(rate);
}

std::optional<double> TorchTrainer::train_epoch(const TensorSet& data, const std::vector<std::int64_t>& order,
                                                const std::atomic<bool>* stop) {
  const std::int64_t n = data.rows();
  NS_CHECK(static_cast<std::int64_t>(order.size()) == n, "TorchTrainer::train_epoch: order is not a permutation");
  impl_->net->train();
  const torch::Tensor all = torch::from_blob(const_cast<std::int64_t*>(order.data()), {n}, torch::kInt64);
  double sum = 0.0;
  std::int64_t batches = 0;
  for (std::int64_t start = 0; start < n; start += impl_->batch_size) {
    if (stop && stop->load()) return std::nullopt;
    const torch::Tensor idx = all.narrow(0, start, std::min<std::int64_t>(impl_->batch_size, n - start));
    const torch::Tensor x = data.impl_->inputs.index_select(0, idx);
    const torch::Tensor y = data.impl_->outputs.index_select(0, idx);
    impl_->adam->zero_grad();
    // Eq. 14: sqrt of the mean over the batch and the 6 outputs of the squared error.
    const torch::Tensor loss = torch::sqrt(torch::mse_loss(impl_->net->forward(x), y));
    loss.backward();
    impl_->adam->step();
    sum += loss.item<double>();
    ++batches;
  }
  return batches ? sum / static_cast<double>(batches) : std::numeric_limits<double>::quiet_NaN();
}

Rmse TorchTrainer::evaluate(const TensorSet& data) {
  torch::NoGradGuard no_grad;
  impl_->net->eval();
  const std::int64_t n = data.rows();
  const std::int64_t outputs = data.impl_->outputs.size(1);
  torch::Tensor sse = torch::zeros({outputs}, torch::kFloat64);
  for (std::int64_t start = 0; start < n; start += kEvalChunk) {
    const std::int64_t len = std::min(kEvalChunk, n - start);
    const torch::Tensor diff =
        (impl_->net->forward(data.impl_->inputs.narrow(0, start, len)) - data.impl_->outputs.narrow(0, start, len))
            .to(torch::kFloat64);
    sse += diff.square().sum(0);
  }
  Rmse r;
  r.per_output.resize(outputs);
  double total = 0.0;
  for (std::int64_t j = 0; j < outputs; ++j) {
    const double s = sse[j].item<double>();
    total += s;
    r.per_output[j] = std::sqrt(s / static_cast<double>(n));
  }
  r.overall = std::sqrt(total / static_cast<double>(n * outputs));
  return r;
}

RowMatrixXf TorchTrainer::forward(const RowMatrixXf& inputs) {
  torch::NoGradGuard no_grad;
  impl_->net->eval();
  return to_matrix(impl_->net->forward(to_tensor(inputs)));
}

nn::Weights TorchTrainer::weights() const {
  nn::Weights w;
  for (const auto& p : impl_->net->named_parameters()) w[p.key()] = to_matrix(p.value());
  return w;
}

void TorchTrainer::set_weights(const nn::Weights& weights) {
  torch::NoGradGuard no_grad;
  for (auto& p : impl_->net->named_parameters()) {
    const auto it = weights.find(p.key());
    NS_CHECK(it != weights.end(), "TorchTrainer::set_weights: no tensor " + p.key());
    torch::Tensor& t = p.value();
    const std::int64_t rows = t.size(0), cols = t.dim() > 1 ? t.size(1) : 1;
    NS_CHECK(it->second.rows() == rows && it->second.cols() == cols,
             "TorchTrainer::set_weights: " + p.key() + " has the wrong shape");
    t.copy_(torch::from_blob(const_cast<float*>(it->second.data()), t.sizes(), torch::kFloat32));
  }
}

std::int64_t TorchTrainer::parameter_count() const {
  std::int64_t n = 0;
  for (const auto& p : impl_->net->parameters()) n += p.numel();
  return n;
}

}  // namespace needlesteer::learn
