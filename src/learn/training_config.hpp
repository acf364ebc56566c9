#pragma once
#include "core/layers.hpp"
// The training file (`needlesteer train FILE.yaml`, schema/train.md): typed sections described
// once by visit_fields(), which the YAML reader and writer (io/) and the reference all follow.
#include <string>
#include <string_view>
#include <vector>

#include "core/config.hpp"
#include "nn/model_file.hpp"

namespace needlesteer::learn {

/// `train:` run identity and reproducibility.
struct TrainSettings {
  std::string name;      // empty: the training file's name without .yaml
  std::string scenario;  // Table I row label; empty: the name
  std::string description;
  unsigned long long seed = 1;
  int threads = 0;  // 0: all cores

  void visit_fields(ConfigVisitor& v) {
    v.text("name", name, {"run name (training_run.name); empty: the training file's name without .yaml"});
    v.text("scenario", scenario,
           {"the Table I row this model belongs to (e.g. \"Deformable gel\"); empty: the name", "paper Table I"});
    v.text("description", description, {"free text stored with the run"});
    v.seed("seed", seed, {"seeds the weight initialisation (torch::manual_seed), the split and the batch order"});
    v.integer("threads", threads, Bounds::non_negative(),
              {"libtorch threads (torch::set_num_threads); 0: all cores; --threads overrides it. The same data, "
               "seed and threads give the same weights bit for bit"});
  }
};

/// `data.split:` fractions of the insertions (trials) per part; they must sum to 1.
struct SplitConfig {
  double train = 0.70, validation = 0.15, test = 0.15;

  void visit_fields(ConfigVisitor& v) {
    v.quantity("train", train, Dimension::kDimensionless, Bounds::open(0, 1),
               {"fraction of the insertions whose samples train the network"});
    v.quantity("validation", validation, Dimension::kDimensionless, Bounds::open(0, 1),
               {"fraction for early stopping and the plateau schedule"});
    v.quantity("test", test, Dimension::kDimensionless, Bounds::open(0, 1),
               {"fraction for the initial and final test RMSE"});
  }
};

/// The trial statuses a `sample` row's trial may have (schema/results.sql).
inline const std::vector<std::string>& trial_status_names() {
  static const std::vector<std::string> names{"pending", "running", "done", "failed", "diverged", "interrupted"};
  return names;
}

/// `data:` which samples of which results databases.
struct DataConfig {
  std::vector<std::string> databases;  // relative to the training file
  std::vector<std::string> variants;   // empty: all
  std::vector<std::string> statuses{"done"};
  int every = 1;
  int label_window = 1;               // outputs averaged over this many consecutive samples
  std::string label_align = "ahead";  // ahead | centred | behind: where the window lies
  double max_end_error = 0.0;         // m: only insertions the expert ended this close (0: all)
  int max_samples = 0;                // 0: all
  SplitConfig split;

  void visit_fields(ConfigVisitor& v) {
    v.text_list("databases", databases,
                {"database paths", "database path", "list of paths", "results databases (schema 2)"}, {},
                {"required: results databases made by `needlesteer study` (dataset.record: true), relative to the "
                 "training file; their samples are pooled (an insertion is a database, variant and trial index)"});
    v.text_list("variants", variants, {"variant names", "variant name", "list of names", "variant names"}, {},
                {"variants whose trials are used; empty: all (a name no database has is an error)"});
    v.text_list("statuses", statuses, {"trial statuses", "trial status", "list of choices", ""}, trial_status_names(),
                {"trial statuses whose samples are used (done: only completed insertions)"});
    v.integer("every", every, Bounds::at_least(1),
              {"use every k-th sample of each insertion (1: all; consecutive steps are nearly alike)"});
    v.integer("label_window", label_window, Bounds::at_least(1),
              {"each sample's output is the mean of the expert's Delta X over it and the next label_window - 1 "
               "samples of its insertion (fewer at the end), before `every`; 1: the expert's own command (paper "
               "III.A). iso-constraint's lateral commands flip sign from one period to the next, so a window "
               "trains on the motion the expert makes rather than on its period-to-period noise"});
    v.choice("label_align", label_align, {"ahead", "centred", "behind"},
             {"where the label window lies: ahead, the sample and the next label_window - 1 (what the expert does "
              "from here on); centred, about the sample; behind, the sample and the previous ones. Windows are cut at "
              "the insertion's ends"});
    v.quantity("max_end_error", max_end_error, Dimension::kLength, Bounds::non_negative(),
               {"use only the insertions whose expert ended within this distance of its target "
                "(trial.end_tip_error): learn from the demonstrations that succeeded; 0: every insertion"});
    v.integer("max_samples", max_samples, Bounds::non_negative(),
              {"keep at most this many samples, drawn at random (seeded) after `every`; 0: all",
               "paper III.A: 1,000,000 samples"});
    visit_section(v, "split", split, {"the split by insertion (all samples of one trial in the same part), seeded"});
  }
};

/// `network:` the inverse model's architecture (schema/model_format.md).
struct NetworkConfig {
  nn::NetworkKind kind = nn::NetworkKind::kFcn;
  std::string layout = "paper";
  std::vector<int> hidden{512, 512, 512};  // fcn
  int width = 256;                         // rfcn
  int blocks = 3;                          // rfcn

  void visit_fields(ConfigVisitor& v) {
    enum_choice(v, "kind", kind, {"fcn", "rfcn"},
                {"fcn: ReLU layers of `hidden` widths; rfcn: an input layer of `width`, `blocks` residual blocks",
                 "paper III.B"});
    v.integer_list("hidden", hidden, {"layer widths", "layer width", "list of integers", "each >= 1, at least one"},
                   Bounds::at_least(1), {"fcn: widths of the ReLU layers"});
    v.choice("layout", layout, {"paper", "needle-frame", "needle-frame-ref"},
             {"what the network sees and says (schema/model_format.md): paper, the EEF pose and T in, Delta X out, "
              "world frame (14 -> 6, eq. 11-13); needle-frame, the EEF pose, then e_p, the tip and aim directions, "
              "e_rcm and the entry point as vectors in the EEF frame in, Delta X in the EEF frame out (21 -> 6; "
              "needs samples of results schema 5); needle-frame-ref, needle-frame and then the virtual target's motion "
              "over the coming period in the EEF frame, the feed-forward the inverse controllers aim with (24 -> 6; "
              "needs samples of results schema 6)",
              "paper III.B (paper)"});
    v.integer("width", width, Bounds::at_least(1), {"rfcn: width of the input layer and of every block"});
    v.integer("blocks", blocks, Bounds::at_least(1), {"rfcn: residual blocks x = relu(x + fc2(relu(fc1(x))))"});
  }
};

/// `optimizer.schedule:` the learning rate per epoch.
struct ScheduleConfig {
  std::string kind = "none";
  int step_epochs = 30;
  double factor = 0.5;
  int plateau_patience = 5;
  double min_learning_rate = 0.0;

  void visit_fields(ConfigVisitor& v) {
    v.choice("kind", kind, {"none", "step", "plateau", "cosine"},
             {"none: constant; step: x factor every step_epochs; plateau: x factor after plateau_patience epochs "
              "without a better validation loss; cosine: half a cosine from learning_rate to min_learning_rate "
              "over the epochs"});
    v.integer("step_epochs", step_epochs, Bounds::at_least(1), {"step: epochs between two reductions"});
    v.quantity("factor", factor, Dimension::kDimensionless, Bounds::open(0, 1),
               {"step, plateau: the reduction factor"});
    v.integer("plateau_patience", plateau_patience, Bounds::at_least(1),
              {"plateau: epochs without a better validation loss before a reduction"});
    v.quantity("min_learning_rate", min_learning_rate, Dimension::kDimensionless, Bounds::non_negative(),
               {"the floor of plateau and the end value of cosine"});
  }
};

/// `optimizer:` Adam with mini-batches, early stopping and a schedule.
struct OptimizerConfig {
  double learning_rate = 1e-3;
  double weight_decay = 0.0;
  int batch_size = 256;
  int epochs = 100;
  int patience = 15;
  ScheduleConfig schedule;

  void visit_fields(ConfigVisitor& v) {
    v.quantity("learning_rate", learning_rate, Dimension::kDimensionless, Bounds::positive(),
               {"Adam's initial learning rate", "Adam's usual default"});
    v.quantity("weight_decay", weight_decay, Dimension::kDimensionless, Bounds::non_negative(),
               {"L2 penalty added to the gradients (PyTorch Adam's weight_decay)"});
    v.integer("batch_size", batch_size, Bounds::at_least(1), {"samples per mini-batch (the last one may be smaller)"});
    v.integer("epochs", epochs, Bounds::at_least(1), {"passes over the training split, at most"});
    v.integer("patience", patience, Bounds::non_negative(),
              {"stop after this many epochs without a better validation loss (the best model is kept); 0: never"});
    visit_section(v, "schedule", schedule, {"the learning-rate schedule"});
  }
};

/// `output:` where the model and the run go.
struct OutputConfig {
  std::string model;     // empty: <first database's folder>/<name>.nsmodel
  std::string database;  // empty: the first data database

  void visit_fields(ConfigVisitor& v) {
    v.text("model", model,
           {"the .nsmodel file to write, relative to the training file; empty: <name>.nsmodel "
            "next to the first database"});
    v.text("database", database,
           {"the results database that receives the training_run row, relative to the "
            "training file; empty: the first of data.databases"});
  }
};

/// `guard:` the out-of-distribution guard written into the model (nn/input_guard.hpp), fitted on
/// the training split's standardized inputs, its threshold on the validation split's.
struct GuardTrainingConfig {
  bool calibrate = true;
  double quantile = 0.999;
  double margin = 1.5;
  double ridge = 1e-6;
  int components = 16;

  void visit_fields(ConfigVisitor& v) {
    v.flag("calibrate", calibrate,
           {"write a guard into the model file (format version 2; controller.guard uses it); false: none (version 1, "
            "which older programs read). Skipped, with a message, when the training split has no more rows than "
            "inputs"});
    v.quantity("quantile", quantile, Dimension::kDimensionless, Bounds{0.0, 1.0, true, false},
               {"the share of validation rows whose distance stays under the threshold's base", "chosen: 0.999"});
    v.quantity("margin", margin, Dimension::kDimensionless, Bounds::positive(),
               {"threshold = margin x that quantile's distance: score 1 is that far", "chosen: 1.5"});
    v.quantity("ridge", ridge, Dimension::kDimensionless, Bounds::positive(),
               {"added to each cluster's covariance (standardized units): an input the training data never varied is "
                "scored against this variance",
                "chosen: 1e-6"});
    v.integer("components", components, Bounds::at_least(1),
              {"clusters of the training inputs (k-means, seeded by train.seed), each with its own mean and "
               "covariance; the distance is the smallest of theirs (a cluster with fewer rows than inputs is dropped)",
               "chosen: 16 (one Gaussian over the dataset's start poses, speeds and motions takes a millimetre error "
               "for normal: docs/results/2026-12-24-drawn-parameters.md)"});
  }
};

/// The training file: its sections in file order.
struct TrainingConfig {
  void visit_fields(ConfigVisitor& v) {
    visit_section(v, "train", train, {"the run: name, Table I scenario, seed, threads"});
    v.section("data", {"the samples: databases, variants, statuses, thinning, the split"},
              [this](ConfigVisitor& d) { data.visit_fields(d); });
    visit_section(v, "network", network, {"the architecture (schema/model_format.md)"});
    visit_section(v, "optimizer", optimizer, {"Adam, mini-batches, early stopping, the learning-rate schedule"});
    visit_section(v, "output", output, {"the model file and the database of the run"});
    visit_section(v, "guard", guard, {"the out-of-distribution guard written with the model (controller.guard)"});
  }

  TrainSettings train;
  DataConfig data;
  NetworkConfig network;
  OptimizerConfig optimizer;
  OutputConfig output;
  GuardTrainingConfig guard;
};

}  // namespace needlesteer::learn
