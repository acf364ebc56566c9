// Study-level behaviour: the study section, variants, --set / --trials, cross-field checks,
// the resolved YAML round trip, the content hash and trial seeds.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <set>

#include "study/study_test_util.hpp"

namespace needlesteer::study {
namespace {
using test::load_error;
using test::load_text;

StudyOverrides sets(std::vector<std::string> items) {
  StudyOverrides o;
  o.set = std::move(items);
  return o;
}

TEST(StudyLoader, StudySectionAndDefaults) {
  const Study s = load_text("study:\n  description: a test\n  seed: 42\n  trials: 7\n", {}, "my_study");
  EXPECT_EQ(s.name, "my_study");  // the file stem
  EXPECT_EQ(s.description, "a test");
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.trials, 7);
  ASSERT_EQ(s.variants.size(), 1u);
  EXPECT_EQ(s.variants[0].name, "open-loop");  // named after controller.kind
  EXPECT_EQ(s.variants[0].controller, "open-loop");
  EXPECT_EQ(load_text("study:\n  name: other\n").name, "other");
  EXPECT_EQ(load_text("needle: {nodes: 5}\n").trials, 200);
}

TEST(StudyLoader, VariantsOverrideOnlyWhatTheyName) {
  const Study s = load_text(
      "tissue:\n  material: {young_modulus: 10 kPa, density: 1050}\n"
      "needle: {nodes: 9}\n"
      "variants:\n"
      "  - name: soft\n"
      "  - name: stiff\n"
      "    tissue: {material: {young_modulus: 30 kPa}}\n"
      "    robot: {max_linear_speed: 1 cm/s}\n");
  ASSERT_EQ(s.variants.size(), 2u);
  const TrialConfig& soft = s.variants[0].config;
  const TrialConfig& stiff = s.variants[1].config;
  EXPECT_EQ(soft.tissue.material.young_modulus, 10e3);
  EXPECT_EQ(stiff.tissue.material.young_modulus, 30e3);
  EXPECT_DOUBLE_EQ(stiff.robot.max_linear_speed, 0.01);
  // Everything else comes from the base, including base keys next to the overridden one.
  EXPECT_EQ(stiff.tissue.material.density, 1050.0);
  EXPECT_EQ(stiff.needle.nodes, 9);
  EXPECT_EQ(soft.robot.max_linear_speed, RobotConfig{}.max_linear_speed);
  // overrides_yaml holds exactly the differences from the base.
  EXPECT_EQ(s.variants[0].overrides_yaml, "");
  EXPECT_EQ(s.variants[1].overrides_yaml,
            "tissue:\n  material:\n    young_modulus: 30000  # Pa\nrobot:\n  max_linear_speed: 0.01  # m/s\n");
}

TEST(StudyLoader, VariantErrors) {
  EXPECT_HAS(load_error("variants:\n  - name: a\n  - name: a\n"), ":3:5: variants[1].name: duplicate variant name 'a'");
  EXPECT_HAS(load_error("variants:\n  - {controller: {kind: open-loop}}\n  - {needle: {nodes: 5}}\n"),
             "duplicate variant name 'open-loop'");  // both default to controller.kind
  EXPECT_HAS(load_error("variants:\n  - name: a\n    neddle: {nodes: 5}\n"),
             ":3:5: variants[0].neddle: unknown key; did you mean 'needle'?");
  EXPECT_HAS(load_error("variants:\n  - name: a\n    study: {trials: 3}\n"), "variants[0].study: unknown key");
  EXPECT_HAS(load_error("variants: {name: a}\n"), "variants: expected a non-empty list");
  EXPECT_HAS(load_error("variants: []\n"), "variants: expected a non-empty list");
  EXPECT_HAS(load_error("variants:\n  - 3\n"), "variants[0]: expected a mapping");
  EXPECT_HAS(load_error("variants:\n  - name: a.b\n"), "'a.b' is not a valid variant name");
  EXPECT_HAS(load_error("variantz:\n  - name: a\n"), "variantz: unknown key; did you mean 'variants'?");
}

TEST(StudyLoader, SetOverridesTheBaseAndOneVariant) {
  const std::string text =
      "study: {trials: 5}\n"
      "variants:\n  - name: a\n  - name: b\n    needle: {nodes: 7}\n";
  const Study s = load_text(text, sets({"tissue.material.young_modulus=8 kPa", "study.seed=9",
                                        "variants.b.needle.nodes=11", "start.entry_point=[0, 1 mm, 0]"}));
  EXPECT_EQ(s.seed, 9u);
  for (const auto& v : s.variants) {
    EXPECT_EQ(v.config.tissue.material.young_modulus, 8e3);
    EXPECT_DOUBLE_EQ(v.config.start.entry_point.y(), 1e-3);
  }
  EXPECT_EQ(s.variants[0].config.needle.nodes, NeedleConfig{}.nodes);
  EXPECT_EQ(s.variants[1].config.needle.nodes, 11);
  EXPECT_EQ(s.overrides.size(), 4u);
  // The effect is part of the resolved study (and so of its hash).
  EXPECT_NE(s.content_hash, load_text(text).content_hash);
  EXPECT_HAS(s.resolved_yaml, "young_modulus: 8000  # Pa");

  StudyOverrides t;
  t.trials = 3;
  EXPECT_EQ(load_text(text, t).trials, 3);
}

TEST(StudyLoader, SetErrors) {
  EXPECT_HAS(load_error("{}\n", sets({"tissue.material.youngs_modulus=8 kPa"})),
             "--set 'tissue.material.youngs_modulus=8 kPa': tissue.material.youngs_modulus: unknown key; did you mean "
             "'young_modulus'?");
  EXPECT_HAS(load_error("{}\n", sets({"tissue.material.young_modulus=3 mm"})),
             "tissue.material.young_modulus: unit 'mm' is a length; expected a pressure");
  EXPECT_HAS(load_error("{}\n", sets({"needle.nodes"})), "--set 'needle.nodes': expected key.path=value");
  EXPECT_HAS(load_error("{}\n", sets({"needle..nodes=3"})), "has an empty part");
  EXPECT_HAS(load_error("{}\n", sets({"needle=3"})), "needle: got '3'; expected a mapping");
  EXPECT_HAS(load_error("variants: [{name: iso}]\n", sets({"variants.isoo.needle.nodes=3"})),
             "unknown variant 'isoo'; did you mean 'iso'?");
  EXPECT_HAS(load_error("{}\n", sets({"variants.open-loop.needle.nodez=3"})),
             "variants.open-loop.needle.nodez: unknown key; did you mean 'nodes'?");
  StudyOverrides t;
  t.trials = 0;
  EXPECT_HAS(load_error("{}\n", t), "--trials: 0 is out of range; expected >= 1");
}

TEST(StudyLoader, CrossFieldChecksNameBothKeys) {
  EXPECT_HAS(load_error("needle: {inner_radius: 1 mm, outer_radius: 0.5 mm}\n"),
             "variant 'open-loop': needle.inner_radius (0.001 m) must be smaller than needle.outer_radius (5e-04 m)");
  EXPECT_HAS(load_error("trajectory: {min_curvature: 6, max_curvature: 5}\n"),
             "trajectory.min_curvature (6 1/m) must not exceed trajectory.max_curvature (5 1/m)");
  EXPECT_HAS(load_error("variants:\n  - name: short\n    needle: {length: 5 cm}\n"),
             ":2:5: variant 'short': needle.length (0.05 m) must exceed trajectory.length + start.tip_offset");
  EXPECT_HAS(load_error("tissue: {mesh: {source: gmsh}}\n"), "tissue.mesh.file must name a .msh file");
}

TEST(StudyLoader, ResolvedYamlRoundTrips) {
  const Study s = load_text(
      "study: {description: \"quotes \\\" and: colons\", seed: 18446744073709551615, trials: 3}\n"
      "tissue:\n  material: {young_modulus: 12.345678901234567 kPa, poisson_ratio: 0.1}\n"
      "  clamp: x+\n"
      "simulation: {dt: 1e-3, gravity: [0, -9.81, 0]}\n"
      "variants:\n  - name: a\n  - name: b\n    trajectory: {length: 3 cm, target_speed: 0.3 mm/s}\n",
      {}, "round");
  const Study again = test::load_text(s.resolved_yaml, {}, "other_stem");
  EXPECT_EQ(again.resolved_yaml, s.resolved_yaml);
  EXPECT_EQ(again.content_hash, s.content_hash);
  EXPECT_EQ(again.name, "round");
  EXPECT_EQ(again.description, s.description);
  EXPECT_EQ(again.seed, 18446744073709551615ull);
  ASSERT_EQ(again.variants.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(again.variants[i].name, s.variants[i].name);
    EXPECT_EQ(again.variants[i].resolved_yaml, s.variants[i].resolved_yaml);
    EXPECT_EQ(again.variants[i].config.tissue.material.young_modulus,
              s.variants[i].config.tissue.material.young_modulus);
  }
  EXPECT_EQ(again.variants[1].config.trajectory.target_speed, 0.3e-3);  // exact, not approximately
  EXPECT_EQ(s.variants[0].config.tissue.material.young_modulus, 12345.678901234567);
  // Every key is written: the resolved text is not just the file's keys.
  EXPECT_HAS(s.resolved_yaml, "gs_max_iterations: 1000\n");
  EXPECT_HAS(s.variants[0].resolved_yaml, "beam: euler-bernoulli\n");
}

TEST(StudyLoader, ContentHashIsStableAndSensitive) {
  const std::string text = "study: {trials: 4}\nneedle: {nodes: 9}\n";
  const Study a = load_text(text, {}, "h");
  const Study b = load_text("# a comment\nneedle:\n  nodes: 9\nstudy:\n  trials: 4\n", {}, "h");
  EXPECT_EQ(a.content_hash.size(), 16u);
  EXPECT_EQ(a.content_hash, b.content_hash);  // same study, different text
  EXPECT_EQ(a.content_hash, load_text(text, {}, "h").content_hash);
  std::set<std::string> hashes{a.content_hash};
  hashes.insert(load_text("study: {trials: 5}\nneedle: {nodes: 9}\n", {}, "h").content_hash);
  hashes.insert(load_text("study: {trials: 4}\nneedle: {nodes: 10}\n", {}, "h").content_hash);
  hashes.insert(load_text(text, {}, "h2").content_hash);  // another name
  hashes.insert(
      load_text("study: {trials: 4}\nneedle: {nodes: 9, density: 7850.000000000001}\n", {}, "h").content_hash);
  EXPECT_EQ(hashes.size(), 5u);
}

TEST(TrialSeed, DeterministicAndDistinct) {
  // Pinned: stored results and resume depend on these values (a changed mixing reruns every
  // stored trial with other targets). From a Python transcription of SplitMix64:
  // splitmix64(splitmix64(seed) ^ index * 0x8CB92BA72F3D8DD7), the seed state advanced first.
  EXPECT_EQ(trial_seed(1, 0), 0x5E41AB087439611EULL);
  EXPECT_EQ(trial_seed(1, 1), 0x6D9B0F37F786C4DFULL);
  EXPECT_EQ(trial_seed(2, 0), 0x64684C4F0FD784B4ULL);
  EXPECT_EQ(trial_seed(0, 0), 0xA706DD2F4D197E6FULL);
  EXPECT_EQ(trial_seed(7, 123), 0xE32EA907166EFD96ULL);
  std::set<std::uint64_t> seen;
  for (int i = 0; i < 1000; ++i) seen.insert(trial_seed(1, i));
  for (int i = 0; i < 1000; ++i) seen.insert(trial_seed(2, i));
  EXPECT_EQ(seen.size(), 2000u);
  EXPECT_NE(trial_seed(0, 0), 0u);
}

}  // namespace
}  // namespace needlesteer::study
