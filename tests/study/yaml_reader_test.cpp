// The YAML reader's checks: every bad-input case names the file position, the key and what was
// expected.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include "study/study_test_util.hpp"

namespace needlesteer::study {
namespace {
using test::load_error;
using test::load_text;

TEST(YamlReader, MissingKeysKeepDefaults) {
  const Study s = load_text("tissue:\n  material:\n    density: 1100\n");
  const TrialConfig defaults;
  const TrialConfig& c = s.variants.at(0).config;
  EXPECT_EQ(c.tissue.material.density, 1100.0);
  EXPECT_NE(defaults.tissue.material.density, 1100.0);
  EXPECT_EQ(c.tissue.material.young_modulus, defaults.tissue.material.young_modulus);
  EXPECT_EQ(c.needle.nodes, defaults.needle.nodes);
  EXPECT_EQ(c.simulation.dt, defaults.simulation.dt);
}

TEST(YamlReader, UnknownKeyHasPositionAndSuggestion) {
  const std::string msg = load_error("tissue:\n  material:\n    youngs_modulus: 8 kPa\n");
  EXPECT_HAS(msg, "t.yaml:3:5: ");
  EXPECT_HAS(msg, "tissue.material.youngs_modulus: unknown key");
  EXPECT_HAS(msg, "did you mean 'young_modulus'?");
  EXPECT_HAS(msg, "poisson_ratio");  // lists the section's keys
}

TEST(YamlReader, UnknownTopLevelKeySuggestsSection) {
  const std::string msg = load_error("study:\n  trials: 3\nneedel:\n  nodes: 5\n");
  EXPECT_HAS(msg, ":3:1: needel: unknown key; did you mean 'needle'?");
}

TEST(YamlReader, UnknownKeyWithoutCloseMatchListsKeys) {
  const std::string msg = load_error("needle:\n  zzzzzzzz: 1\n");
  EXPECT_HAS(msg, "needle.zzzzzzzz: unknown key; expected one of: length");
  EXPECT_EQ(msg.find("did you mean"), std::string::npos) << msg;
}

TEST(YamlReader, WrongTypes) {
  EXPECT_HAS(load_error("needle:\n  length: {a: 1}\n"), ":2:11: needle.length: got a mapping; expected a length");
  EXPECT_HAS(load_error("needle:\n  nodes: 2.5\n"), "needle.nodes: '2.5' is not an integer");
  EXPECT_HAS(load_error("needle:\n  nodes: [1, 2]\n"), "needle.nodes: got a list; expected an integer");
  EXPECT_HAS(load_error("tissue: 5\n"), ":1:9: tissue: got '5'; expected a mapping of keys");
  EXPECT_HAS(load_error("tissue:\n  mesh:\n    size: [1, 2]\n"),
             "tissue.mesh.size: got a list; expected a list of 3 values");
  EXPECT_HAS(load_error("tissue:\n  mesh:\n    size: [1, 2, x]\n"), ":3:18: tissue.mesh.size[2]: 'x' is not a number");
  EXPECT_HAS(load_error("study:\n  seed: -3\n"), "study.seed: '-3' is not a seed");
  EXPECT_HAS(load_error("needle:\n  length:\n"), "needle.length: got no value; expected a length");
}

TEST(YamlReader, OutOfRangeValues) {
  EXPECT_HAS(load_error("tissue:\n  material:\n    young_modulus: 0\n"),
             ":3:20: tissue.material.young_modulus: 0 Pa is out of range; expected > 0 Pa");
  EXPECT_HAS(load_error("tissue:\n  material:\n    young_modulus: -8 kPa\n"), "-8000 Pa is out of range");
  EXPECT_HAS(load_error("tissue:\n  material:\n    poisson_ratio: 0.5\n"),
             "tissue.material.poisson_ratio: 0.5 is out of range; expected in (-1, 0.5)");
  EXPECT_HAS(load_error("tissue:\n  material:\n    poisson_ratio: -1\n"), "expected in (-1, 0.5)");
  EXPECT_HAS(load_error("simulation:\n  dt: 0 ms\n"), "simulation.dt: 0 s is out of range; expected > 0 s");
  EXPECT_HAS(load_error("study:\n  trials: 0\n"), ":2:11: study.trials: 0 is out of range; expected >= 1");
  EXPECT_HAS(load_error("needle:\n  nodes: 99999999999\n"), "needle.nodes: 99999999999 is out of range");
  // Bounds are inclusive where documented so: the edges themselves load.
  EXPECT_EQ(load_text("study:\n  trials: 1\n").trials, 1);
  EXPECT_EQ(
      load_text("tissue:\n  material:\n    poisson_ratio: 0.49\n").variants[0].config.tissue.material.poisson_ratio,
      0.49);
}

TEST(YamlReader, WrongUnitNamesKeyLineAndExpectedUnit) {
  const std::string msg = load_error("# gel\ntissue:\n  material:\n    young_modulus: 3 mm\n");
  EXPECT_HAS(msg, "t.yaml:4:20: tissue.material.young_modulus: unit 'mm' is a length; expected a pressure");
  EXPECT_HAS(msg, "kPa");
  EXPECT_HAS(load_error("simulation:\n  dt: 20 parsecs\n"), "simulation.dt: unknown unit 'parsecs'; expected a time");
  EXPECT_HAS(load_error("needle:\n  poisson_ratio: 0.3 mm\n"),
             "needle.poisson_ratio: unit 'mm' is a length; expected a plain number");
}

TEST(YamlReader, ChoiceListsOptions) {
  const std::string msg = load_error("needle:\n  beam: timoshenk\n");
  EXPECT_HAS(msg, ":2:9: needle.beam: 'timoshenk' is not a valid choice; did you mean 'timoshenko'?");
  EXPECT_HAS(msg, "euler-bernoulli, timoshenko");
  EXPECT_HAS(load_error("robot:\n  kind: kuka\n"),
             "robot.kind: 'kuka' is not a valid choice; expected one of: ideal, ur3e");
}

TEST(YamlReader, MalformedYamlReportsParserPosition) {
  const std::string msg = load_error("tissue:\n  material: {young_modulus: 8 kPa\nneedle:\n  nodes: 3\n");
  EXPECT_HAS(msg, "t.yaml:");
  EXPECT_HAS(msg, "malformed YAML");
  const std::string tabs = load_error("needle:\n  nodes: 3\n bad: [\n");
  EXPECT_HAS(tabs, "malformed YAML");
}

TEST(YamlReader, DuplicateKeysAreErrors) {
  EXPECT_HAS(load_error("needle:\n  nodes: 3\n  nodes: 4\n"), ":3:3: needle.nodes: duplicate key (first given at ");
}

TEST(YamlReader, UnitsAreConvertedToSi) {
  const Study s = load_text(
      "needle:\n  length: 150 mm\n"
      "tissue:\n  material:\n    young_modulus: 8 kPa\n    rayleigh_mass: 50 Hz\n"
      "trajectory:\n  target_speed: 2 mm/s\n"
      "simulation:\n  dt: 20 ms\n"
      "robot:\n  max_angular_speed: 0.2 rad/s\n"
      "start:\n  entry_point: [1 cm, 0, -5 mm]\n");
  const TrialConfig& c = s.variants[0].config;
  EXPECT_DOUBLE_EQ(c.needle.length, 0.150);
  EXPECT_DOUBLE_EQ(c.tissue.material.young_modulus, 8000.0);
  EXPECT_DOUBLE_EQ(c.tissue.material.rayleigh_mass, 50.0);  // a frequency key
  EXPECT_DOUBLE_EQ(c.trajectory.target_speed, 0.002);
  EXPECT_DOUBLE_EQ(c.simulation.dt, 0.020);
  EXPECT_DOUBLE_EQ(c.robot.max_angular_speed, 0.2);
  EXPECT_DOUBLE_EQ(c.start.entry_point.x(), 0.01);
  EXPECT_DOUBLE_EQ(c.start.entry_point.z(), -0.005);
}

TEST(YamlReader, EmptyOrNonMappingFileIsAnError) {
  EXPECT_HAS(load_error(""), "the study file is empty");
  EXPECT_HAS(load_error("- 1\n- 2\n"), "the study: got a list; expected a mapping of keys (study, tissue");
  EXPECT_HAS(test::input_error([] { load_study("/nonexistent/dir/x.yaml"); }), "cannot read the study file");
}

}  // namespace
}  // namespace needlesteer::study
