// The training file: defaults, lists, --set, the resolved form, and the errors (file:line:col,
// key path, "did you mean").
#include "learn/training_loader.hpp"
#include "core/layers.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "learn/training_reference.hpp"
#include "learn_test_util.hpp"

namespace needlesteer::learn {
namespace {

using testing::ScratchDir;
using testing::write_file;

std::string error_of(const std::filesystem::path& file, const TrainingOverrides& o = {}) {
  try {
    load_training(file, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The shipped training files (studies/train_*.yaml) load and write into the repository: models/,
// or results/ for the round-0 models of studies/dagger.sh (its last round ships under models/).
TEST(TrainingLoader, EveryShippedTrainingFileLoads) {
  const std::filesystem::path studies = std::filesystem::path(NEEDLESTEER_SOURCE_DIR) / "studies";
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(studies)) {
    const std::string stem = entry.path().stem().string();
    if (entry.path().extension() != ".yaml" || !stem.starts_with("train_")) continue;
    SCOPED_TRACE(entry.path().string());
    const TrainingSpec s = load_training(entry.path());
    const auto folder = s.model_path().lexically_normal().parent_path();
    EXPECT_TRUE(folder.filename() == "models" || folder.filename() == "results") << folder;
    EXPECT_EQ(folder.parent_path(), std::filesystem::path(NEEDLESTEER_SOURCE_DIR).lexically_normal()) << folder;
    EXPECT_FALSE(s.database_paths().empty());
    ++n;
  }
  EXPECT_GE(n, 1);  // train_gel_fcn.yaml
}

TEST(TrainingLoader, DefaultsFillEveryKeyAndPathsResolveNextToTheFile) {
  ScratchDir dir("learn");
  const auto file = write_file(dir / "gel_fcn.yaml", "data:\n  databases: [../results/a.sqlite, /abs/b.sqlite]\n");
  const TrainingSpec s = load_training(file);
  const TrainingConfig& c = s.config;
  EXPECT_EQ(c.train.name, "gel_fcn");
  EXPECT_EQ(c.train.scenario, "gel_fcn");
  EXPECT_EQ(c.network.kind, NetworkKind::kFcn);
  EXPECT_EQ(c.network.hidden, (std::vector<int>{512, 512, 512}));
  EXPECT_EQ(c.data.statuses, (std::vector<std::string>{"done"}));
  EXPECT_DOUBLE_EQ(c.data.split.train, 0.70);
  EXPECT_DOUBLE_EQ(c.optimizer.learning_rate, 1e-3);
  EXPECT_EQ(c.optimizer.batch_size, 256);
  EXPECT_EQ(c.optimizer.patience, 15);
  ASSERT_EQ(s.database_paths().size(), 2u);
  EXPECT_EQ(s.database_paths()[0], (dir.path().parent_path() / "results/a.sqlite").lexically_normal());
  EXPECT_EQ(s.database_paths()[1], std::filesystem::path("/abs/b.sqlite"));
  EXPECT_EQ(s.output_database(), s.database_paths()[0]);
  EXPECT_EQ(s.model_path(), s.database_paths()[0].parent_path() / "gel_fcn.nsmodel");
}

TEST(TrainingLoader, ResolvedYamlReadsBackToTheSameConfig) {
  ScratchDir dir("learn");
  const auto file =
      write_file(dir / "t.yaml",
                 "train: {name: run1, seed: 18446744073709551615}\n"
                 "data:\n  databases: [a.sqlite, 'b c.sqlite']\n  variants: [x, y]\n"
                 "  statuses: [done, failed]\n  every: 3\n  split: {train: 0.5, validation: 0.25, test: 0.25}\n"
                 "network: {kind: rfcn, width: 32, blocks: 2, hidden: [8]}\n"
                 "optimizer: {schedule: {kind: cosine, min_learning_rate: 1e-5}}\n");
  const TrainingSpec s = load_training(file);
  const auto again = write_file(dir / "again.yaml", s.resolved_yaml);
  const TrainingSpec r = load_training(again);
  EXPECT_EQ(r.resolved_yaml, s.resolved_yaml);
  EXPECT_EQ(r.config.data.databases, (std::vector<std::string>{"a.sqlite", "b c.sqlite"}));
  EXPECT_EQ(r.config.data.variants, (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(r.config.data.statuses, (std::vector<std::string>{"done", "failed"}));
  EXPECT_EQ(r.config.network.hidden, (std::vector<int>{8}));
  EXPECT_EQ(r.config.train.seed, 18446744073709551615ULL);
  EXPECT_EQ(r.config.optimizer.schedule.kind, "cosine");
  EXPECT_NE(s.resolved_yaml.find("  hidden: [8]\n"), std::string::npos) << s.resolved_yaml;
}

TEST(TrainingLoader, SetAndThreadsOverrideTheFileAndAreResolved) {
  ScratchDir dir("learn");
  const auto file = write_file(dir / "t.yaml", "data: {databases: [a.sqlite]}\noptimizer: {epochs: 10}\n");
  TrainingOverrides o;
  o.set = {"optimizer.epochs=4", "network.hidden=[64, 32]", "data.databases=[c.sqlite]", "data.split.train=0.8",
           "data.split.test=0.05"};
  o.threads = 2;
  const TrainingSpec s = load_training(file, o);
  EXPECT_EQ(s.config.optimizer.epochs, 4);
  EXPECT_EQ(s.config.network.hidden, (std::vector<int>{64, 32}));
  EXPECT_EQ(s.config.data.databases, (std::vector<std::string>{"c.sqlite"}));
  EXPECT_EQ(s.config.train.threads, 2);
  EXPECT_NE(s.resolved_yaml.find("  threads: 2\n"), std::string::npos);
  EXPECT_EQ(s.overrides.size(), 5u);
}

TEST(TrainingLoader, UnknownKeyNamesFileLineColumnAndSuggests) {
  ScratchDir dir("learn");
  const auto file = write_file(dir / "t.yaml", "data:\n  databases: [a.sqlite]\noptimizer:\n  learning_rat: 0.1\n");
  const std::string e = error_of(file);
  EXPECT_NE(e.find((dir / "t.yaml").string() + ":4:3: optimizer.learning_rat: unknown key; did you mean "
                                               "'learning_rate'?"),
            std::string::npos)
      << e;
  const auto top = write_file(dir / "u.yaml", "dat:\n  databases: [a.sqlite]\n");
  EXPECT_NE(error_of(top).find(":1:1: dat: unknown key; did you mean 'data'?"), std::string::npos) << error_of(top);
  const auto in_list_section = write_file(dir / "v.yaml", "data:\n  databses: [a.sqlite]\n");
  EXPECT_NE(error_of(in_list_section).find(":2:3: data.databses: unknown key; did you mean 'databases'?"),
            std::string::npos)
      << error_of(in_list_section);
}

TEST(TrainingLoader, BadValuesAreInputErrorsWithTheKey) {
  ScratchDir dir("learn");
  const auto cases = std::vector<std::pair<std::string, std::string>>{
      {"data: {databases: [a.sqlite], statuses: [don]}\n",
       "data.statuses[0]: 'don' is not a trial status; did you "
       "mean 'done'?"},
      {"data: {databases: a.sqlite}\n", "data.databases: got 'a.sqlite'; expected a list of database paths"},
      {"data: {databases: [a.sqlite]}\nnetwork: {hidden: [512, 0]}\n", "network.hidden[1]: got '0'"},
      {"data: {databases: [a.sqlite]}\nnetwork: {kind: cnn}\n", "network.kind: 'cnn' is not a valid choice"},
      {"data: {databases: [a.sqlite]}\noptimizer: {batch_size: 0}\n", "optimizer.batch_size: 0 is out of range"},
      {"data: {databases: [a.sqlite]}\noptimizer: {schedule: {kind: exp}}\n", "optimizer.schedule.kind: 'exp'"},
      {"train: {name: x}\n", "data.databases: no database given"},
      {"data: {databases: [a.sqlite], split: {train: 0.7, validation: 0.2, test: 0.2}}\n",
       ":1:38: data.split: train + validation + test = 1.1; expected 1"},
      {"data: {databases: [a.sqlite, a.sqlite]}\n", "data.databases[1]: 'a.sqlite' is listed twice"},
      {"[1, 2]\n", "expected a mapping of sections"},
      {"data: {databases: [a.sqlite]\n", "malformed YAML"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    std::string name = "c";  // appended: GCC 12 warns falsely (-Wrestrict, bug 105329) on "c" + string
    const auto file = write_file(dir / name.append(std::to_string(i)).append(".yaml"), cases[i].first);
    EXPECT_NE(error_of(file).find(cases[i].second), std::string::npos) << cases[i].first << " -> " << error_of(file);
  }
  const auto ok = write_file(dir / "ok.yaml", "data: {databases: [a.sqlite]}\n");
  TrainingOverrides o;
  o.set = {"data.split.validation=0.3"};
  EXPECT_NE(error_of(ok, o).find("--set 'data.split.validation=0.3': data.split: train + validation + test = 1.15"),
            std::string::npos)
      << error_of(ok, o);
  o.set = {"optimizer.epoch=3"};
  EXPECT_NE(error_of(ok, o).find("optimizer.epoch: unknown key; did you mean 'epochs'?"), std::string::npos);
  EXPECT_NE(error_of(dir / "missing.yaml").find("cannot read the training file"), std::string::npos);
}

TEST(TrainingReference, SchemaTrainMdIsTheGeneratedReference) {
  std::ifstream in(std::string(NEEDLESTEER_SOURCE_DIR) + "/schema/train.md", std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), training_reference_markdown())
      << "schema/train.md is stale: regenerate with needlesteer train --reference > schema/train.md";
  // Every key of every section is in it, lists included.
  for (const char* key : {"`train.seed`", "`data.databases`", "`data.split.validation`", "`network.hidden`",
                          "`optimizer.schedule.kind`", "`output.model`"})
    EXPECT_NE(training_reference_markdown().find(key), std::string::npos) << key;
}

}  // namespace
}  // namespace needlesteer::learn
