// --import: TorchScript modules written from C++ (torch::jit::Module + register_parameter +
// define(), since C++ cannot script a class) with the parameter names of schema/model_format.md,
// as torch.jit.script(FCN(...)).save() writes them from Python. The only test file with libtorch.
#include <gtest/gtest.h>
#include <torch/script.h>
#include "core/layers.hpp"

#include "core/error.hpp"
#include "learn/torch_import.hpp"
#include "learn/torch_trainer.hpp"
#include "learn/training_run.hpp"
#include "learn_test_util.hpp"
#include "nn/model_file.hpp"

namespace needlesteer::learn {
namespace {

using testing::make_dataset_db;
using testing::ScratchDir;
using testing::small_training_yaml;
using testing::SyntheticStudy;
using testing::write_file;

struct ModuleSpec {
  nn::Architecture arch;
  nn::Weights weights;
  std::string activation = "torch.relu";  // the forward's; anything else differs from the architecture
  bool forward = true;
  std::optional<Scalers> scalers;
  int scaler_buffers = 4;  // how many of the four to write
};

torch::Tensor tensor_of(const nn::Weights::mapped_type& m, bool bias) {
  const std::vector<std::int64_t> shape =
      bias ? std::vector<std::int64_t>{m.rows()} : std::vector<std::int64_t>{m.rows(), m.cols()};
  return torch::from_blob(const_cast<float*>(m.data()), shape, torch::kFloat32).clone();
}

int g_class = 0;  // unique class names: each jit::Module is its own TorchScript class

torch::jit::Module linear(const ModuleSpec& s, const std::string& name) {
  torch::jit::Module l("Linear" + std::to_string(g_class++));
  if (s.weights.count(name + ".weight"))
    l.register_parameter("weight", tensor_of(s.weights.at(name + ".weight"), false), false);
  if (s.weights.count(name + ".bias"))
    l.register_parameter("bias", tensor_of(s.weights.at(name + ".bias"), true), false);
  if (s.forward) l.define("def forward(self, x):\n  return torch.linear(x, self.weight, self.bias)\n");
  return l;
}

void save_module(const std::filesystem::path& path, const ModuleSpec& s) {
  torch::jit::Module m("Net" + std::to_string(g_class++));
  const std::string act = s.activation;
  std::string body = "def forward(self, x):\n";
  if (s.arch.kind == NetworkKind::kFcn) {
    torch::jit::Module hidden("ModuleList" + std::to_string(g_class++));
    for (std::size_t k = 0; k < s.arch.hidden.size(); ++k) {
      hidden.register_module(std::to_string(k), linear(s, "hidden." + std::to_string(k)));
      body += "  x = " + act + "(getattr(self.hidden, '" + std::to_string(k) + "').forward(x))\n";
    }
    m.register_module("hidden", hidden);
  } else {
    m.register_module("inp", linear(s, "inp"));
    torch::jit::Module blocks("ModuleList" + std::to_string(g_class++));
    body += "  x = " + act + "(self.inp.forward(x))\n";
    for (int k = 0; k < s.arch.blocks; ++k) {
      torch::jit::Module b("Block" + std::to_string(g_class++));
      const std::string p = "blocks." + std::to_string(k) + ".";
      b.register_module("fc1", linear(s, p + "fc1"));
      b.register_module("fc2", linear(s, p + "fc2"));
      if (s.forward)
        b.define("def forward(self, x):\n  return " + act + "(x + self.fc2.forward(" + act +
                 "(self.fc1.forward(x))))\n");
      blocks.register_module(std::to_string(k), b);
      body += "  x = getattr(self.blocks, '" + std::to_string(k) + "').forward(x)\n";
    }
    m.register_module("blocks", blocks);
  }
  m.register_module("out", linear(s, "out"));
  for (const auto& [name, w] : s.weights)  // tensors outside the architecture ride along at top level
    if (name.rfind("extra", 0) == 0) m.register_parameter(name, tensor_of(w, false), false);
  if (s.scalers) {
    const Eigen::VectorXd* v[] = {&s.scalers->input.mean, &s.scalers->input.scale, &s.scalers->output.mean,
                                  &s.scalers->output.scale};
    const char* names[] = {"input_mean", "input_scale", "output_mean", "output_scale"};
    for (int i = 0; i < s.scaler_buffers; ++i)
      m.register_buffer(names[i],
                        torch::from_blob(const_cast<double*>(v[i]->data()), {v[i]->size()}, torch::kFloat64).clone());
  }
  body += "  return self.out.forward(x)\n";
  if (s.forward) m.define(body);
  m.save(path.string());
}

class Import : public ::testing::Test {
 protected:
  void SetUp() override {
    SyntheticStudy s;
    s.trials = 10;
    s.samples_per_trial = 30;
    make_dataset_db(dir_ / "data.sqlite", s);
    file_ = write_file(dir_ / "small.yaml", small_training_yaml());
  }
  RunOutcome run(const std::filesystem::path& module, const std::vector<std::string>& set = {}) {
    TrainingOverrides o;
    o.set = set;
    RunOptions options;
    options.import_module = module;
    options.command_line = "needlesteer train small.yaml --import " + module.string();
    return run_training(load_training(file_, o), options);
  }
  std::string error_of(const ModuleSpec& s, const std::vector<std::string>& set = {}) {
    const auto path = dir_ / ("bad" + std::to_string(g_class) + ".pt");
    save_module(path, s);
    try {
      run(path, set);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  static ModuleSpec fcn16() {
    ModuleSpec s;
    s.arch.kind = NetworkKind::kFcn;
    s.arch.hidden = {16, 16};
    TrainerOptions o;
    o.seed = 21;
    s.weights = TorchTrainer(s.arch, o).weights();
    return s;
  }
  ScratchDir dir_{"learn"};
  std::filesystem::path file_;
};

TEST_F(Import, AnFcnModuleIsEvaluatedAndStoredAsImported) {
  const ModuleSpec s = fcn16();
  save_module(dir_ / "net.pt", s);
  const RunOutcome o = run(dir_ / "net.pt");
  EXPECT_EQ(o.status, "imported");
  EXPECT_EQ(o.epochs_run, 0);
  EXPECT_TRUE(std::isfinite(o.final_loss));
  for (const auto& [name, w] : s.weights) EXPECT_EQ(o.model.weights.at(name), w) << name;
  const nn::ModelFile m = nn::read_model_file(o.model_path);
  for (const auto& [name, w] : s.weights) EXPECT_EQ(m.weights.at(name), w) << name;
  EXPECT_NE(m.provenance_json.find("--import"), std::string::npos);

  // Scalers fitted on the training split exactly as training would: a 0-epoch comparison.
  TrainerOptions to;
  to.seed = 21;
  TorchTrainer check(s.arch, to);
  const TrainingSpec spec = load_training(file_);
  const PreparedData data =
      prepare_data(load_dataset(spec.config.data, spec.database_paths(), 3), spec.config.data.split, 3);
  EXPECT_EQ(m.input_scaler.mean, data.input_scaler.mean);
  EXPECT_EQ(check.evaluate(TensorSet(data.part(Part::kTest))).overall, o.final_loss);

  Database db(dir_ / "data.sqlite", Database::Mode::kReadWrite);
  EXPECT_EQ(db.query_int("SELECT COUNT(*) FROM training_run WHERE status = 'imported' AND initial_loss IS NULL"
                         " AND final_loss > 0 AND epochs_run = 0 AND model_hash IS NOT NULL"),
            1);
}

TEST_F(Import, AnRfcnModuleBringsItsOwnScalers) {
  ModuleSpec s;
  s.arch.kind = NetworkKind::kRfcn;
  s.arch.width = 12;
  s.arch.blocks = 2;
  s.weights = TorchTrainer(s.arch, TrainerOptions{}).weights();
  Scalers sc;
  sc.input = {Eigen::VectorXd::LinSpaced(14, -1, 1), Eigen::VectorXd::LinSpaced(14, 0.5, 2)};
  sc.output = {Eigen::VectorXd::LinSpaced(6, 1, 2), Eigen::VectorXd::LinSpaced(6, 0.1, 0.2)};
  s.scalers = sc;
  save_module(dir_ / "rfcn.pt", s);
  const RunOutcome o = run(dir_ / "rfcn.pt", {"network.kind=rfcn", "network.width=12", "network.blocks=2"});
  EXPECT_EQ(o.model.input_scaler.mean, sc.input.mean);
  EXPECT_EQ(o.model.output_scaler.scale, sc.output.scale);
  EXPECT_EQ(o.model.weights.at("blocks.1.fc1.weight"), s.weights.at("blocks.1.fc1.weight"));
}

TEST_F(Import, AMismatchingModuleIsAnInputErrorNamingTheTensor) {
  ModuleSpec wrong_shape = fcn16();
  wrong_shape.weights["hidden.1.weight"] = nn::Weights::mapped_type::Ones(8, 16);
  wrong_shape.forward = false;
  EXPECT_NE(error_of(wrong_shape)
                .find("tensor 'hidden.1.weight' has shape [8, 16]; network: fcn [16, 16] needs "
                      "[16, 16]"),
            std::string::npos)
      << error_of(wrong_shape);

  ModuleSpec missing = fcn16();
  missing.weights.erase("out.bias");
  missing.forward = false;
  EXPECT_NE(error_of(missing).find("no tensor 'out.bias' [6]"), std::string::npos) << error_of(missing);

  ModuleSpec extra = fcn16();
  extra.weights["extra_gain"] = nn::Weights::mapped_type::Ones(2, 2);
  EXPECT_NE(error_of(extra).find("unexpected tensor 'extra_gain' [2, 2]"), std::string::npos) << error_of(extra);

  const ModuleSpec fcn = fcn16();  // the right module against another network: in the file
  EXPECT_NE(error_of(fcn, {"network.hidden=[16, 16, 16]"}).find("no tensor 'hidden.2.weight'"), std::string::npos);

  ModuleSpec sigmoid = fcn16();  // right tensors, another function
  sigmoid.activation = "torch.sigmoid";
  EXPECT_NE(error_of(sigmoid).find("forward() differs from fcn [16, 16]"), std::string::npos) << error_of(sigmoid);

  ModuleSpec partial = fcn16();
  partial.scalers = Scalers{{Eigen::VectorXd::Zero(14), Eigen::VectorXd::Ones(14)},
                            {Eigen::VectorXd::Zero(6), Eigen::VectorXd::Ones(6)}};
  partial.scaler_buffers = 2;
  EXPECT_NE(error_of(partial).find("2 of the 4 scaler buffers"), std::string::npos) << error_of(partial);

  write_file(dir_ / "junk.pt", "not a zip");
  try {
    run(dir_ / "junk.pt");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a TorchScript module"), std::string::npos) << e.what();
  }
  Database db(dir_ / "data.sqlite", Database::Mode::kReadWrite);
  EXPECT_EQ(db.query_int("SELECT COUNT(*) FROM training_run"), 0);  // nothing stored for a refused module
}

// The shortest files a TorchScript reader can meet: refused with the file's name and what is
// wrong, without a crash inside libtorch.
TEST(ImportFile, RefusesAnEmptyAndAOneByteFile) {
  ScratchDir dir("learn");
  nn::Architecture arch;
  arch.hidden = {4};
  const RowMatrixXf probe = RowMatrixXf::Zero(2, arch.input_size);
  const auto refused = [&](const std::filesystem::path& p, const std::string& problem) {
    try {
      import_torchscript(p, arch, probe);
      ADD_FAILURE() << "imported " << p;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), p.string());
      EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
    }
  };
  refused(write_file(dir.path() / "empty.pt", ""), "is empty (0 bytes), not a TorchScript module");
  refused(write_file(dir.path() / "one.pt", "P"), "not a TorchScript module (torch.jit.save)");
  refused(dir.path() / "missing.pt", "no such TorchScript module");
}

}  // namespace
}  // namespace needlesteer::learn
