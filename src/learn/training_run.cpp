#include "learn/training_run.hpp"
#include "core/layers.hpp"

#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "core/stopwatch.hpp"
#include "io/host_name.hpp"
#include "learn/epoch_progress.hpp"
#include "learn/lr_schedule.hpp"
#include "learn/provenance.hpp"
#include "learn/torch_import.hpp"
#include "learn/torch_trainer.hpp"
#include "learn/training_record.hpp"
#include "needlesteer/version.hpp"
#include "study/runner.hpp"

namespace needlesteer::learn {
namespace {

constexpr std::uint64_t kOrderStream = 103;  // Rng stream of the batch order (see dataset.cpp, split.cpp)
constexpr std::uint64_t kProbeStream = 104;  // of the inputs that probe an imported module's forward
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The state shared by the train and import paths.
struct Context {
  const TrainingSpec& spec;
  const RunOptions& options;
  int threads = 1;
  nn::Architecture arch;
  Dataset dataset;
  PreparedData data;
  std::optional<nn::InputGuard> guard;  // guard.calibrate: fitted before the parts go to the trainer
};

void say(const RunOptions& o, const std::string& line) {
  if (o.log) *o.log << line << "\n" << std::flush;
}

void calibrate(Context& c) {
  if (!c.spec.config.guard.calibrate) return;
  const std::int64_t n = c.arch.input_size, rows = c.data.samples(Part::kTrain);
  if (rows <= n || c.data.samples(Part::kValidation) < 1) {
    say(c.options, "guard: not fitted (" + std::to_string(rows) + " training rows for " + std::to_string(n) +
                       " inputs): the model is written without one");
    return;
  }
  c.guard = fit_guard(c.data, c.spec.config.guard, c.spec.config.train.seed);
  say(c.options, "guard: " + std::to_string(c.guard->components()) + " clusters, threshold " +
                     std::to_string(c.guard->threshold) + " (" + std::to_string(c.spec.config.guard.margin) +
                     " x the validation rows' " + std::to_string(c.spec.config.guard.quantile) + " quantile)");
}

RunStart run_start(const Context& c, const RunOutcome& o, std::optional<double> initial_loss) {
  const TrainingConfig& cfg = c.spec.config;
  RunStart r;
  r.name = cfg.train.name;
  r.scenario = cfg.train.scenario;
  r.source_path = c.spec.source_path;
  r.yaml = c.spec.yaml_text;
  r.resolved_yaml = c.spec.resolved_yaml;
  r.architecture = nn::network_kind_name(c.arch.kind);
  r.datasets_json = datasets_json(c.dataset.databases);
  r.program_version = kVersion;
  r.git_revision = kGitRevision;
  r.host = host_name();
  r.threads = c.threads;
  r.seed = cfg.train.seed;
  r.n_train = o.samples[0];
  r.n_validation = o.samples[1];
  r.n_test = o.samples[2];
  r.trials_train = o.insertions[0];
  r.trials_validation = o.insertions[1];
  r.trials_test = o.insertions[2];
  r.initial_loss = initial_loss;
  return r;
}

// The run as the model file's provenance.training records it.
io::Json training_value(const Context& c, const RunOutcome& o, io::Json test_rmse) {
  io::Json split = io::Json::object();
  const char* names[] = {"train", "validation", "test"};
  for (std::size_t p = 0; p < kParts; ++p)
    split[names[p]] = {{"samples", o.samples[p]}, {"insertions", o.insertions[p]}};
  return {{"run_id", o.run_id},
          {"database", o.database.string()},
          {"name", c.spec.config.train.name},
          {"scenario", c.spec.config.train.scenario},
          {"status", o.status},
          {"architecture", describe_architecture(c.arch)},
          {"seed", c.spec.config.train.seed},
          {"threads", c.threads},
          {"initial_loss", o.initial_loss},
          {"final_loss", o.final_loss},
          {"best_epoch", o.best_epoch > 0 ? io::Json(o.best_epoch) : io::Json()},
          {"epochs_run", o.epochs_run},
          {"split", std::move(split)},
          {"test_rmse", std::move(test_rmse)},
          {"datasets", datasets_value(c.dataset.databases)},
          {"resolved_yaml", c.spec.resolved_yaml}};
}

// Writes the model file and completes the run row.
void finish(Context& c, TrainingRecorder& rec, RunOutcome& o, const nn::Weights& weights, const Rmse& test,
            const Stopwatch& wall) {
  o.test_rmse.resize(nn::kModelOutputs);
  for (int j = 0; j < nn::kModelOutputs; ++j) o.test_rmse[j] = test.per_output[j] * c.data.output_scaler.scale[j];
  const io::Json rmse = test_rmse_value(test, c.data.output_scaler, nn::layout_output_names(c.dataset.layout));
  nn::ModelFile& m = o.model;
  m.arch = c.arch;
  m.inputs = nn::layout_input_names(c.dataset.layout);
  m.outputs = nn::layout_output_names(c.dataset.layout);
  m.input_scaler = c.data.input_scaler;
  m.output_scaler = c.data.output_scaler;
  m.weights = weights;
  m.guard = c.guard;
  m.provenance_json =
      provenance_json(provenance_commands(c.dataset.databases, c.options.command_line), training_value(c, o, rmse));
  if (o.model_path.has_parent_path()) std::filesystem::create_directories(o.model_path.parent_path());
  nn::write_model_file(o.model_path, m);
  RunEnd end;
  end.final_loss = o.final_loss;
  if (o.best_epoch > 0) end.best_epoch = o.best_epoch;
  end.epochs_run = o.epochs_run;
  end.test_rmse_json = io::json_text(rmse, io::JsonLayout::kSpaced);
  end.model_path = o.model_path.string();
  end.model_hash = m.payload_hash;
  end.status = o.status;
  end.wall_s = wall.elapsed_ms() / 1e3;
  rec.finish(end);
  say(c.options, "model: " + o.model_path.string() + " (" + m.payload_hash + "); run " + std::to_string(o.run_id) +
                     " (" + o.status + ") in " + o.database.string());
}

void import_module(Context& c, TrainingRecorder& rec, RunOutcome& o, const Stopwatch& wall) {
  // Probe inputs in standardized space, so the check does not depend on the scalers.
  RowMatrixXf probe(32, c.arch.input_size);
  Rng rng = Rng::for_trial(c.spec.config.train.seed, kProbeStream, 0);
  for (Eigen::Index i = 0; i < probe.size(); ++i) probe.data()[i] = static_cast<float>(rng.normal());
  const ImportedModule mod = import_torchscript(c.options.import_module, c.arch, probe);
  c.data = prepare_data(c.dataset, c.spec.config.data.split, c.spec.config.train.seed, mod.scalers);
  calibrate(c);
  say(c.options, std::string("scalers: ") + (mod.scalers ? "the module's buffers" : "fitted on the training split"));

  TrainerOptions topt;
  topt.threads = c.threads;
  topt.seed = c.spec.config.train.seed;
  TorchTrainer net(c.arch, topt);
  net.set_weights(mod.weights);
  if (mod.probe_outputs) {
    const RowMatrixXf ours = net.forward(probe);
    const double diff = (ours - *mod.probe_outputs).cwiseAbs().maxCoeff();
    const double size = 1.0 + ours.cwiseAbs().maxCoeff();
    if (!(diff <= 1e-4 * size))
      throw InputError(c.options.import_module.string(),
                       "the module's forward() differs from " + describe_architecture(c.arch) +
                           " with its own weights (max difference " + io::json_number(diff) +
                           " on standardized outputs): it is not the network of schema/model_format.md");
  }
  const Rmse test = net.evaluate(TensorSet(c.data.part(Part::kTest)));
  o.status = "imported";
  o.initial_loss = kNaN;
  o.final_loss = test.overall;
  for (std::size_t p = 0; p < kParts; ++p) {
    o.samples[p] = c.data.parts[p].rows();
    o.insertions[p] = c.data.insertions[p];
  }
  o.run_id = rec.begin(run_start(c, o, std::nullopt));
  say(c.options,
      "imported " + c.options.import_module.string() + ": test RMSE " + format_loss(test.overall) + " (standardized)");
  finish(c, rec, o, mod.weights, test, wall);
}

void train(Context& c, TrainingRecorder& rec, RunOutcome& o, const Stopwatch& wall) {
  const TrainingConfig& cfg = c.spec.config;
  const OptimizerConfig& opt = cfg.optimizer;
  c.data = prepare_data(c.dataset, cfg.data.split, cfg.train.seed);
  calibrate(c);
  c.dataset.inputs.resize(0, 0);  // the standardized copies are all that training needs
  c.dataset.outputs.resize(0, 0);
  const TensorSet train_set(c.data.part(Part::kTrain));
  const TensorSet val_set(c.data.part(Part::kValidation));
  const TensorSet test_set(c.data.part(Part::kTest));
  for (std::size_t p = 0; p < kParts; ++p) {
    o.samples[p] = c.data.parts[p].rows();
    o.insertions[p] = c.data.insertions[p];
    c.data.parts[p] = PartData{};  // now held by the tensor sets
  }

  TrainerOptions topt{opt.learning_rate, opt.weight_decay, opt.batch_size, cfg.train.seed, c.threads};
  TorchTrainer net(c.arch, topt);
  o.initial_loss = net.evaluate(test_set).overall;
  o.status = "running";
  o.run_id = rec.begin(run_start(c, o, o.initial_loss));
  say(c.options, "split: " + std::to_string(o.samples[0]) + " / " + std::to_string(o.samples[1]) + " / " +
                     std::to_string(o.samples[2]) + " samples (train / validation / test) from " +
                     std::to_string(o.insertions[0]) + " / " + std::to_string(o.insertions[1]) + " / " +
                     std::to_string(o.insertions[2]) + " insertions");
  say(c.options, describe_architecture(c.arch) + ": " + std::to_string(net.parameter_count()) + " parameters, " +
                     std::to_string(c.threads) + " thread(s); initial test RMSE " + format_loss(o.initial_loss) +
                     "; run " + std::to_string(o.run_id) + " in " + o.database.string());

  LrSchedule schedule(opt.schedule, opt.learning_rate, opt.epochs);
  Rng order_rng = Rng::for_trial(cfg.train.seed, kOrderStream, 0);
  std::vector<std::int64_t> order(static_cast<std::size_t>(train_set.rows()));
  nn::Weights best = net.weights();  // no epoch finished: the initial network is the best so far
  double best_val = std::numeric_limits<double>::infinity();
  int since_best = 0;
  double epoch_seconds = 0.0;
  bool interrupted = false;
  for (int epoch = 1; epoch <= opt.epochs; ++epoch) {
    std::iota(order.begin(), order.end(), 0);
    for (std::size_t i = order.size(); i > 1; --i)
      std::swap(order[i - 1], order[static_cast<std::size_t>(order_rng.next_u64() % i)]);
    const double rate = schedule.rate();
    net.set_learning_rate(rate);
    const Stopwatch sw;
    const std::optional<double> train_loss = net.train_epoch(train_set, order, c.options.stop);
    const double train_s = sw.elapsed_ms() / 1e3;
    if (!train_loss) {
      interrupted = true;
      say(c.options, "interrupted in epoch " + std::to_string(epoch) + ": keeping the best model so far");
      break;
    }
    const double val = net.evaluate(val_set).overall;
    if (!std::isfinite(*train_loss) || !std::isfinite(val)) {
      say(c.options, "epoch " + std::to_string(epoch) + ": the loss is not finite (diverged); keeping the best model");
      break;
    }
    const double seconds = sw.elapsed_ms() / 1e3;
    epoch_seconds += seconds;
    const bool improved = val < best_val;
    if (improved) {
      best_val = val;
      best = net.weights();
      o.best_epoch = epoch;
      since_best = 0;
    } else {
      ++since_best;
    }
    const double per_s = static_cast<double>(train_set.rows()) / std::max(train_s, 1e-9);
    rec.epoch({epoch, *train_loss, val, rate, per_s, seconds});
    o.epochs_run = epoch;
    say(c.options, format_epoch_line({epoch, opt.epochs, *train_loss, val, rate, per_s, improved,
                                      epoch_seconds / epoch * (opt.epochs - epoch)}));
    if (c.options.stop && c.options.stop->load()) {
      interrupted = true;
      say(c.options, "interrupted after epoch " + std::to_string(epoch) + ": keeping the best model so far");
      break;
    }
    if (opt.patience > 0 && since_best >= opt.patience) {
      say(c.options, "early stop: no better validation loss for " + std::to_string(opt.patience) + " epochs");
      break;
    }
    schedule.after_epoch(epoch, val);
  }
  net.set_weights(best);
  const Rmse test = net.evaluate(test_set);
  o.final_loss = test.overall;
  o.status = interrupted ? "interrupted" : "done";
  say(c.options, "best epoch " + (o.best_epoch > 0 ? std::to_string(o.best_epoch) : std::string("none")) +
                     ": validation " + format_loss(o.best_epoch > 0 ? best_val : kNaN) + ", test RMSE " +
                     format_loss(o.final_loss) + " (initial " + format_loss(o.initial_loss) + ")");
  finish(c, rec, o, best, test, wall);
}

}  // namespace

nn::InputGuard fit_guard(const PreparedData& data, const GuardTrainingConfig& guard, std::uint64_t seed) {
  nn::GuardCalibration cal;
  cal.quantile = guard.quantile;
  cal.margin = guard.margin;
  cal.ridge = guard.ridge;
  cal.components = guard.components;
  cal.seed = seed;
  return nn::calibrate_guard(data.part(Part::kTrain).inputs, data.part(Part::kValidation).inputs, cal);
}

nn::ModelFile add_guard(const TrainingSpec& spec, const std::filesystem::path& model_path, const RunOptions& options) {
  nn::ModelFile model = nn::read_model_file(model_path);
  const nn::InputLayout layout = nn::model_layout(model);
  if (layout != network_layout(spec.config.network))
    throw InputError(model_path.string(), "holds a " + std::string(nn::layout_name(layout)) +
                                              " network; the training file's network.layout is " +
                                              spec.config.network.layout);
  const Dataset dataset = load_dataset(spec.config.data, spec.database_paths(), spec.config.train.seed, layout);
  say(options, "data: " + std::to_string(dataset.rows()) + " samples from " +
                   std::to_string(dataset.insertions.size()) + " insertions");
  // The model's own scalers: the guard scores the inputs the network standardizes.
  const PreparedData data = prepare_data(dataset, spec.config.data.split, spec.config.train.seed,
                                         Scalers{model.input_scaler, model.output_scaler});
  model.guard = fit_guard(data, spec.config.guard, spec.config.train.seed);
  io::Json provenance = io::parse_json(model.provenance_json).value;
  provenance["guard"] = {{"command", options.command_line},
                         {"datasets", datasets_value(dataset.databases)},
                         {"program_version", kVersion},
                         {"git_revision", kGitRevision}};
  model.provenance_json = io::json_text(provenance, io::JsonLayout::kCompact);
  nn::write_model_file(model_path, model);
  say(options, "guard: " + std::to_string(model.guard->components()) + " clusters, threshold " +
                   std::to_string(model.guard->threshold) + " on " + std::to_string(model.guard->validation_rows) +
                   " validation rows; model " + model_path.string() + " (" + model.payload_hash + ")");
  return model;
}

nn::InputLayout network_layout(const NetworkConfig& n) {
  const auto layout = nn::layout_from_name(n.layout);
  if (!layout) throw InputError("network.layout", "'" + n.layout + "' is not paper, needle-frame or needle-frame-ref");
  return *layout;
}

nn::Architecture architecture_of(const NetworkConfig& n) {
  nn::Architecture a;
  a.kind = n.kind;
  a.hidden = n.hidden;
  a.width = n.width;
  a.blocks = n.blocks;
  a.input_size = nn::layout_input_size(network_layout(n));
  return a;
}

RunOutcome run_training(const TrainingSpec& spec, const RunOptions& options) {
  const Stopwatch wall;
  Context c{spec, options, resolve_threads(spec.config.train.threads), architecture_of(spec.config.network), {},
            {},   {}};
  RunOutcome o;
  o.database = spec.output_database();
  o.model_path = spec.model_path();
  TrainingRecorder rec(o.database);  // refuses a database that is not ours before the slow part
  c.dataset = load_dataset(spec.config.data, spec.database_paths(), spec.config.train.seed,
                           network_layout(spec.config.network));
  say(options, "data: " + std::to_string(c.dataset.rows()) + " samples from " +
                   std::to_string(c.dataset.insertions.size()) + " insertions in " +
                   std::to_string(c.dataset.databases.size()) + " database(s)");
  if (options.import_module.empty()) train(c, rec, o, wall);
  else import_module(c, rec, o, wall);
  return o;
}

}  // namespace needlesteer::learn
