// `needlesteer train` end to end: exit codes (0, 2, 3, 130), progress on stderr, --quiet, and
// SIGTERM during training (the best model so far written, the run stored 'interrupted').
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include "cli/cli_run.hpp"
#include "cli/exit_codes.hpp"
#include "learn_test_util.hpp"

namespace needlesteer::learn {
namespace {

using testing::make_dataset_db;
using testing::run_cli;
using testing::ScratchDir;
using testing::small_training_yaml;
using testing::SyntheticStudy;
using testing::write_file;

class CliTrain : public ::testing::Test {
 protected:
  void SetUp() override {
    SyntheticStudy s;
    s.trials = 12;
    s.samples_per_trial = 40;
    make_dataset_db(dir_ / "data.sqlite", s);
    write_file(dir_ / "small.yaml", small_training_yaml());
  }
  // The path of `name` in the scratch folder, shell-quoted (appended: GCC 12's false -Wrestrict
  // on "'" + string, bug 105329).
  std::string q(const std::string& name) const {
    std::string s = "'";
    return s.append((dir_ / name).string()).append("'");
  }
  ScratchDir dir_{"learn_cli"};
};

TEST_F(CliTrain, TrainsWithProgressOnStderrAndNothingOnStdout) {
  const auto r = run_cli("train " + q("small.yaml") + " --threads 1", dir_.path());
  ASSERT_EQ(r.code, exit_code::kOk) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("epoch 1/3  train "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("samples/s  ETA "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("model: "), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir_ / "small.nsmodel"));
  Database db(dir_ / "data.sqlite", Database::Mode::kReadWrite);
  EXPECT_EQ(db.query_int("SELECT COUNT(*) FROM training_run WHERE status = 'done' AND epochs_run = 3"), 1);
  EXPECT_EQ(db.query_int("SELECT COUNT(*) FROM training_epoch"), 3);
  Statement st(db, "SELECT model_path FROM training_run");
  ASSERT_TRUE(st.step());

  const auto quiet = run_cli("train " + q("small.yaml") + " --quiet --set optimizer.epochs=1", dir_.path());
  EXPECT_EQ(quiet.code, exit_code::kOk) << quiet.err;
  EXPECT_TRUE(quiet.err.empty()) << quiet.err;
}

TEST_F(CliTrain, BadInputExitsWith3AndUsageWith2) {
  write_file(dir_ / "bad.yaml", "data:\n  databases: [data.sqlite]\n  evry: 2\n");
  const auto bad = run_cli("train " + q("bad.yaml"), dir_.path());
  EXPECT_EQ(bad.code, exit_code::kBadInput);
  EXPECT_NE(bad.err.find("bad.yaml:3:3: data.evry: unknown key; did you mean 'every'?"), std::string::npos) << bad.err;

  {
    Database foreign(dir_ / "foreign.sqlite", Database::Mode::kReadWriteCreate);
    foreign.exec("CREATE TABLE t (x);");
  }
  const auto foreign = run_cli("train " + q("small.yaml") + " --set data.databases=[foreign.sqlite]", dir_.path());
  EXPECT_EQ(foreign.code, exit_code::kBadInput);
  EXPECT_NE(foreign.err.find("not a needlesteer results database"), std::string::npos) << foreign.err;

  const auto none = run_cli("train " + q("small.yaml") + " --set data.statuses=[diverged]", dir_.path());
  EXPECT_EQ(none.code, exit_code::kBadInput);
  EXPECT_NE(none.err.find("no samples"), std::string::npos) << none.err;

  const auto module = run_cli("train " + q("small.yaml") + " --import " + q("small.yaml"), dir_.path());
  EXPECT_EQ(module.code, exit_code::kBadInput);
  EXPECT_NE(module.err.find("not a TorchScript module"), std::string::npos) << module.err;

  EXPECT_EQ(run_cli("train", dir_.path()).code, exit_code::kUsage);
  EXPECT_EQ(run_cli("train " + q("small.yaml") + " --threads -1", dir_.path()).code, exit_code::kUsage);
  const auto ref = run_cli("train --reference", dir_.path());
  EXPECT_EQ(ref.code, exit_code::kOk);
  EXPECT_EQ(ref.out.rfind("# Training file reference", 0), 0u);
}

TEST_F(CliTrain, SigtermKeepsTheBestModelStoresInterruptedAndExits130) {
  const std::string err = (dir_ / "train.err").string();
  const std::string script = "'" + std::string(NEEDLESTEER_EXE) + "' train " + q("small.yaml") +
                             " --set optimizer.epochs=100000 2>'" + err +
                             "' & pid=$!; "
                             "i=0; while [ $i -lt 600 ] && ! grep -q 'epoch  *2/' '" +
                             err +
                             "' 2>/dev/null; do sleep 0.05; i=$((i+1)); done; "
                             "kill -TERM $pid; wait $pid; exit $?";
  write_file(dir_ / "sigterm.sh", script);
  const int status = std::system(("sh '" + (dir_ / "sigterm.sh").string() + "'").c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), exit_code::kInterrupted);
  EXPECT_TRUE(std::filesystem::exists(dir_ / "small.nsmodel"));
  Database db(dir_ / "data.sqlite", Database::Mode::kReadWrite);
  EXPECT_EQ(db.query_int("SELECT COUNT(*) FROM training_run WHERE status = 'interrupted' AND epochs_run >= 2"
                         " AND best_epoch >= 1 AND model_hash IS NOT NULL AND finished_at IS NOT NULL"),
            1);
}

}  // namespace
}  // namespace needlesteer::learn
