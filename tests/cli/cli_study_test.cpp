// End-to-end: `needlesteer study` on the smoke study with the real insertion program, resume,
// refusals, and exit codes for usage errors and bad studies.
#include <gtest/gtest.h>

#include <fstream>

#include "cli/exit_codes.hpp"
#include "cli_run.hpp"

namespace needlesteer {
namespace {

using testing::cat;
using testing::CliScratch;
using testing::run_cli;

const std::string kSmoke = cat({"'", NEEDLESTEER_SOURCE_DIR, "/studies/smoke.yaml'"});

TEST(CliStudy, RunsResumesAndReports) {
  CliScratch dir("study");
  const std::string db = cat({"'", (dir / "s.sqlite").string(), "'"});
  const auto run = run_cli(cat({"study ", kSmoke, " --trials 2 --threads 2 --db ", db}), dir.path());
  ASSERT_EQ(run.code, exit_code::kOk) << run.err;
  EXPECT_NE(run.err.find("2/2 trials"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("open-loop"), std::string::npos) << run.err;  // closing table
  const auto json = run_cli(cat({"results --json ", db}), dir.path());
  ASSERT_EQ(json.code, exit_code::kOk) << json.err;
  EXPECT_NE(json.out.find("\"done\": 2"), std::string::npos) << json.out;
  EXPECT_EQ(json.out.find("\"mean\": null"), std::string::npos) << json.out;  // errors were stored
  // Resume: nothing left to run.
  const auto again = run_cli(cat({"study ", kSmoke, " --trials 2 --quiet --db ", db}), dir.path());
  ASSERT_EQ(again.code, exit_code::kOk) << again.err;
  EXPECT_EQ(again.err, "");
  // A changed study is refused, suggesting --fresh; --fresh starts over.
  const auto changed = run_cli(cat({"study ", kSmoke, " --trials 2 --set record.every=4 --db ", db}), dir.path());
  EXPECT_EQ(changed.code, exit_code::kBadInput);
  EXPECT_NE(changed.err.find("--fresh"), std::string::npos) << changed.err;
  const auto fresh =
      run_cli(cat({"study ", kSmoke, " --trials 1 --set record.every=4 --fresh --quiet --db ", db}), dir.path());
  ASSERT_EQ(fresh.code, exit_code::kOk) << fresh.err;
  EXPECT_NE(run_cli(cat({"results --json ", db}), dir.path()).out.find("\"done\": 1"), std::string::npos);
}

TEST(CliStudy, DefaultDatabaseIsUnderResults) {
  CliScratch dir("study_default");
  const auto run = run_cli(cat({"study ", kSmoke, " --trials 1 --quiet"}), dir.path(), /*in_scratch=*/true);
  ASSERT_EQ(run.code, exit_code::kOk) << run.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "results/smoke.sqlite"));
}

TEST(CliStudy, ExitCodesForUsageErrorsAndBadStudies) {
  CliScratch dir("study_bad");
  const std::string db = cat({"'", (dir / "s.sqlite").string(), "'"});
  EXPECT_EQ(run_cli("study", dir.path()).code, exit_code::kUsage);
  EXPECT_EQ(run_cli(cat({"study ", kSmoke, " --threads -1 --db ", db}), dir.path()).code, exit_code::kUsage);
  EXPECT_EQ(run_cli(cat({"study ", kSmoke, " --bogus --db ", db}), dir.path()).code, exit_code::kUsage);
  const auto shard = run_cli(cat({"study ", kSmoke, " --shard 3/2 --db ", db}), dir.path());
  EXPECT_EQ(shard.code, exit_code::kBadInput);
  EXPECT_NE(shard.err.find("--shard"), std::string::npos) << shard.err;
  EXPECT_EQ(run_cli(cat({"study '", (dir / "missing.yaml").string(), "' --db ", db}), dir.path()).code,
            exit_code::kBadInput);
  { std::ofstream(dir / "bad.yaml") << "study:\n  trials: 2\ntisue:\n  material: {}\n"; }
  const auto bad = run_cli(cat({"study '", (dir / "bad.yaml").string(), "' --db ", db}), dir.path());
  EXPECT_EQ(bad.code, exit_code::kBadInput);
  EXPECT_FALSE(std::filesystem::exists(dir / "s.sqlite"));  // bad input creates no database
  // --fresh never deletes a file that is not a results database.
  { std::ofstream(dir / "notes.sqlite") << "precious notes that are not a database\n"; }
  const auto foreign =
      run_cli(cat({"study ", kSmoke, " --trials 1 --fresh --db '", (dir / "notes.sqlite").string(), "'"}), dir.path());
  EXPECT_EQ(foreign.code, exit_code::kBadInput);
  std::ifstream in(dir / "notes.sqlite");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "precious notes that are not a database");
  // An empty file (what `sqlite3 file.sqlite` leaves after a look at a missing database) holds
  // nothing: --fresh replaces it.
  { std::ofstream empty(dir / "empty.sqlite"); }
  const auto empty =
      run_cli(cat({"study ", kSmoke, " --trials 1 --fresh --quiet --db '", (dir / "empty.sqlite").string(), "'"}),
              dir.path());
  EXPECT_EQ(empty.code, exit_code::kOk) << empty.err;
}

}  // namespace
}  // namespace needlesteer
