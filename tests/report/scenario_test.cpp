// Which experiment a stored variant belongs to, from its resolved YAML.
#include "report/scenario.hpp"
#include "core/layers.hpp"

#include <gtest/gtest.h>

namespace needlesteer::report {
namespace {

TEST(Scenario, ClassifiesTheGelCasesAndMarksDatasetStudies) {
  EXPECT_EQ(classify_scenario("trajectory: {shape: arc}\n", "x").kind, ScenarioKind::kStaticCurved);
  EXPECT_EQ(classify_scenario("tissue: {motion: {waveform: sine}}\n", "x").kind, ScenarioKind::kMovingStraight);
  EXPECT_EQ(classify_scenario("trajectory: {shape: straight}\n", "x").kind, ScenarioKind::kStaticStraight);
  // A dataset study's expert runs are learning data, not a comparison: figures leave them out.
  EXPECT_FALSE(classify_scenario("dataset: {record: false}\n", "x").dataset);
  EXPECT_FALSE(classify_scenario("trajectory: {shape: straight}\n", "dataset_gel").dataset);
  EXPECT_TRUE(classify_scenario("dataset: {record: true, every: 1}\n", "x").dataset);
}

}  // namespace
}  // namespace needlesteer::report
