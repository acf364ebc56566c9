// End-to-end: a dataset study (dataset.record, grid targets) stores one learning sample per
// control step; shards + merge and thread counts give the same sample table as one run, and a
// resume adds nothing.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include "cli/exit_codes.hpp"
#include "cli_run.hpp"
#include "store/sqlite.hpp"

namespace needlesteer::cli {
namespace {

using testing::cat;
using testing::CliScratch;
using testing::run_cli;

// The smoke gel with obj-constraint as the expert, a 2 x 2 target grid, 1 cm insertions.
const std::string kStudy = cat({"study '", NEEDLESTEER_SOURCE_DIR, "/studies/smoke.yaml' --quiet",
                                " --set controller.kind=obj-constraint --set trajectory.length=1cm",
                                " --set targets.sampling=grid --set targets.grid_u=2 --set targets.grid_v=2",
                                " --set targets.max_angle=0.2 --set dataset.record=true --set dataset.every=2"});
const std::string kArgs = kStudy + " --trials 4";

// Every sample row with its trial index, as text (the comparison is exact).
std::string dump_samples(const std::filesystem::path& db_path) {
  Database db(db_path, Database::Mode::kReadWrite);
  Statement st(db,
               "SELECT trial_index, step, x, y, z, rx, ry, rz, e_x, e_y, e_z, theta1, theta2, rcm_x, rcm_y, rcm_z,"
               " dx, dy, dz, drx, dry, drz FROM dataset_sample ORDER BY trial_index, step");
  std::string out;
  char buf[40];
  while (st.step()) {
    for (int c = 0; c < 22; ++c) {
      std::snprintf(buf, sizeof buf, "%.17g ", st.column_double(c));
      out += buf;
    }
    out += '\n';
  }
  return out;
}

TEST(CliDataset, SamplesAreStoredPerStepAndEqualAcrossThreadsAndShards) {
  CliScratch dir("dataset");
  const auto db = [&](const char* n) { return (dir / n).string(); };
  ASSERT_EQ(run_cli(cat({kArgs, " --threads 1 --db '", db("one.sqlite"), "'"}), dir.path()).code, exit_code::kOk);
  ASSERT_EQ(run_cli(cat({kArgs, " --threads 2 --db '", db("two.sqlite"), "'"}), dir.path()).code, exit_code::kOk);
  ASSERT_EQ(run_cli(cat({kArgs, " --shard 0/2 --db '", db("s0.sqlite"), "'"}), dir.path()).code, exit_code::kOk);
  ASSERT_EQ(run_cli(cat({kArgs, " --shard 1/2 --db '", db("s1.sqlite"), "'"}), dir.path()).code, exit_code::kOk);
  const auto merged =
      run_cli(cat({"merge '", db("m.sqlite"), "' '", db("s0.sqlite"), "' '", db("s1.sqlite"), "'"}), dir.path());
  ASSERT_EQ(merged.code, exit_code::kOk) << merged.err;

  const std::string one = dump_samples(db("one.sqlite"));
  EXPECT_EQ(one, dump_samples(db("two.sqlite")));
  EXPECT_EQ(one, dump_samples(db("m.sqlite")));
  {
    Database d(db("one.sqlite"), Database::Mode::kReadWrite);
    // Every other step of each of the 4 done trials: ceil(n_steps / 2) samples.
    EXPECT_EQ(d.query_int("SELECT COUNT(*) FROM trial WHERE status = 'done'"), 4);
    EXPECT_EQ(d.query_int("SELECT COUNT(*) FROM sample"), d.query_int("SELECT SUM((n_steps + 1) / 2) FROM trial"));
    EXPECT_EQ(d.query_int("SELECT COUNT(*) FROM sample WHERE step % 2 != 0"), 0);
    // Four distinct grid targets.
    EXPECT_EQ(d.query_int("SELECT COUNT(DISTINCT round(target_y, 9) || ',' || round(target_z, 9)) FROM trial"), 4);
  }
  // Resume: nothing to run, nothing added.
  ASSERT_EQ(run_cli(cat({kArgs, " --db '", db("one.sqlite"), "'"}), dir.path()).code, exit_code::kOk);
  EXPECT_EQ(one, dump_samples(db("one.sqlite")));
}

TEST(CliDataset, AGridTooSmallForTheTrialsFailsThoseTrials) {
  CliScratch dir("dataset_grid");
  const auto run = run_cli(cat({kStudy, " --trials 5 --db '", (dir / "g.sqlite").string(), "'"}), dir.path());
  ASSERT_EQ(run.code, exit_code::kOk) << run.err;
  Database d(dir / "g.sqlite", Database::Mode::kReadWrite);
  EXPECT_EQ(d.query_int("SELECT COUNT(*) FROM trial WHERE status = 'failed' AND trial_index = 4"
                        " AND reason LIKE '%beyond the 2 x 2 target grid%'"),
            1);
}

// dataset.label_with: the open-loop insertion drives, obj-constraint labels. The sample table
// keeps the executed command beside the label (exec_*: NULL in a plain dataset), and `results`
// reports how often the two differ.
TEST(CliDataset, RelabelledSamplesKeepTheExecutedCommandAndResultsReportTheDisagreement) {
  CliScratch dir("dataset_relabel");
  const std::string db = (dir / "r.sqlite").string(), plain = (dir / "p.sqlite").string();
  const std::string relabel = cat({"study '", NEEDLESTEER_SOURCE_DIR, "/studies/smoke.yaml' --quiet --trials 2",
                                   " --set controller.kind=open-loop --set trajectory.length=1cm",
                                   " --set targets.max_angle=0.2 --set dataset.record=true --set record.every=1"});
  const auto r = run_cli(cat({relabel, " --set dataset.label_with=obj-constraint --db '", db, "'"}), dir.path());
  ASSERT_EQ(r.code, exit_code::kOk) << r.err;
  ASSERT_EQ(run_cli(cat({relabel, " --db '", plain, "'"}), dir.path()).code, exit_code::kOk);
  {
    Database d(db, Database::Mode::kReadWrite);
    const auto n = d.query_int("SELECT COUNT(*) FROM sample");
    EXPECT_GT(n, 0);
    EXPECT_EQ(d.query_int("SELECT COUNT(*) FROM sample WHERE exec_dx IS NOT NULL AND exec_drz IS NOT NULL"), n);
    // The executed command is the time series' Delta X (record.every 1).
    EXPECT_EQ(d.query_int("SELECT COUNT(*) FROM sample s JOIN step x ON x.trial_id = s.trial_id AND x.step = s.step"
                          " WHERE s.exec_dx = x.dx_x AND s.exec_dy = x.dx_y AND s.exec_drz = x.dx_rz"),
              n);
    EXPECT_GT(d.query_int("SELECT COUNT(*) FROM sample WHERE abs(exec_dy - dy) > 1e-9"), 0);
    Database q(plain, Database::Mode::kReadWrite);
    EXPECT_EQ(q.query_int("SELECT COUNT(*) FROM sample WHERE exec_dx IS NOT NULL"), 0);
    EXPECT_GT(q.query_int("SELECT COUNT(*) FROM sample"), 0);
  }
  const auto text = run_cli(cat({"results '", db, "'"}), dir.path());
  ASSERT_EQ(text.code, exit_code::kOk) << text.err;
  EXPECT_NE(text.out.find("expert relabelling"), std::string::npos) << text.out;
  const auto json = run_cli(cat({"results --json '", db, "'"}), dir.path());
  EXPECT_NE(json.out.find("\"off_label_share\": "), std::string::npos) << json.out;
  EXPECT_EQ(run_cli(cat({"results '", plain, "'"}), dir.path()).out.find("expert relabelling"), std::string::npos);
}

}  // namespace
}  // namespace needlesteer::cli
