// A trial's stored result depends only on (study, variant, trial index): the same study with 1
// thread, 2 threads, and as 2 shards merged stores identical metrics.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include "runner_test_util.hpp"
#include "store/merge.hpp"

namespace needlesteer::study {
namespace {

using testing::double_programs;
using testing::double_study;
using testing::dump_metrics;
using testing::RunnerScratch;

TEST(RunnerDeterminism, ThreadsAndShardsStoreIdenticalMetrics) {
  RunnerScratch dir("determinism");
  const Study s = double_study(9, 2);
  const auto programs = double_programs(s, nullptr);
  RunOptions one;
  one.threads = 1;
  run_study(s, programs, dir / "t1.sqlite", one);
  RunOptions two;
  two.threads = 2;
  run_study(s, programs, dir / "t2.sqlite", two);
  for (int i = 0; i < 2; ++i) {
    RunOptions shard;
    shard.threads = 2;
    shard.shard = Shard{i, 2};
    run_study(s, programs, dir / ("s" + std::to_string(i) + ".sqlite"), shard);
  }
  merge_databases(dir / "merged.sqlite", {dir / "s0.sqlite", dir / "s1.sqlite"});

  const std::string reference = dump_metrics(dir / "t1.sqlite");
  ASSERT_GT(std::count(reference.begin(), reference.end(), '\n'), 18 * 5);  // 18 trials, their steps
  ASSERT_NE(reference.find("diverged"), std::string::npos);
  EXPECT_EQ(dump_metrics(dir / "t2.sqlite"), reference);
  EXPECT_EQ(dump_metrics(dir / "merged.sqlite"), reference);

  // The comparison can fail: another study seed gives other metrics.
  const Study other = double_study(9, 2, 43);
  run_study(other, double_programs(other, nullptr), dir / "other.sqlite", one);
  EXPECT_NE(dump_metrics(dir / "other.sqlite"), reference);
}

}  // namespace
}  // namespace needlesteer::study
