// `base:` (a study inherits from another file) and `sweep:` (variants generated over axes):
// merging, cycles, where errors point, the expansion's order, names and values.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <filesystem>
#include <fstream>
#include <map>

#include "study/study_test_util.hpp"

namespace needlesteer::study {
namespace {
using test::input_error;
using test::load_error;
using test::load_text;

// Writes the files (relative paths) into a fresh folder and returns it.
std::filesystem::path write_files(const std::map<std::string, std::string>& files) {
  const auto dir = test::write_study("unused", "").parent_path();
  for (const auto& [name, text] : files) {
    std::filesystem::create_directories((dir / name).parent_path());
    std::ofstream(dir / name) << text;
  }
  return dir;
}

constexpr const char* kBase =
    "study: {seed: 5, trials: 3}\n"
    "tissue:\n"
    "  material: {young_modulus: 10 kPa, poisson_ratio: 0.4}\n"
    "start: {direction: [1, 0, 0]}\n"
    "controller: {kind: iso-constraint}\n"
    "variants:\n"
    "  - name: a\n"
    "  - name: b\n"
    "    needle: {nodes: 7}\n";

TEST(StudyBase, MapsMergeKeyByKeyListsAndScalarsReplace) {
  const auto dir = write_files({{"base.yaml", kBase},
                                {"child.yaml",
                                 "base: base.yaml\n"
                                 "study: {trials: 4}\n"
                                 "tissue:\n  material: {young_modulus: 20 kPa}\n"
                                 "start: {direction: [0, 1, 0]}\n"}});
  const Study s = load_study(dir / "child.yaml");
  EXPECT_EQ(s.name, "child");        // the file that is run names the study
  EXPECT_EQ(s.seed, 5u);             // from the base
  EXPECT_EQ(s.trials, 4);            // the child's
  ASSERT_EQ(s.variants.size(), 2u);  // the base's variants, over the merged base
  const TrialConfig& b = s.variants[1].config;
  EXPECT_EQ(b.tissue.material.young_modulus, 20e3);
  EXPECT_EQ(b.tissue.material.poisson_ratio, 0.4);  // kept beside the overridden key
  EXPECT_EQ(b.start.direction, Vec3(0, 1, 0));      // a list replaces, it is not merged
  EXPECT_EQ(b.needle.nodes, 7);
  EXPECT_EQ(b.controller.kind, "iso-constraint");
  EXPECT_EQ(s.bases, std::vector<std::string>{"base.yaml"});
  EXPECT_EQ(s.inheritance_comment(), "# base: base.yaml\n");
  EXPECT_EQ(s.yaml_text.substr(0, 16), "base: base.yaml\n");
}

TEST(StudyBase, ResolvesToTheStudyItReplaces) {
  // A child and the single file holding the same keys are one study: same resolved YAML and hash.
  const auto dir = write_files(
      {{"base.yaml", kBase}, {"child.yaml", "base: base.yaml\ntissue: {material: {young_modulus: 20 kPa}}\n"}});
  std::string flat_text = kBase;
  flat_text.replace(flat_text.find("10 kPa"), 6, "20 kPa");
  const Study child = load_study(dir / "child.yaml");
  const Study flat = test::load_text(flat_text, {}, "child");
  EXPECT_EQ(child.resolved_yaml, flat.resolved_yaml);
  EXPECT_EQ(child.content_hash, flat.content_hash);
  EXPECT_EQ(flat.inheritance_comment(), "");
}

TEST(StudyBase, AChildsVariantsReplaceTheBases) {
  const auto dir = write_files({{"base.yaml", kBase},
                                {"child.yaml", "base: base.yaml\nvariants:\n  - name: c\n    needle: {nodes: 9}\n"},
                                {"one.yaml", "base: base.yaml\nvariants: ~\n"}});
  const Study s = load_study(dir / "child.yaml");
  ASSERT_EQ(s.variants.size(), 1u);
  EXPECT_EQ(s.variants[0].name, "c");
  EXPECT_EQ(s.variants[0].config.needle.nodes, 9);
  const Study one = load_study(dir / "one.yaml");  // no variants: one, named after the controller
  ASSERT_EQ(one.variants.size(), 1u);
  EXPECT_EQ(one.variants[0].name, "iso-constraint");
}

TEST(StudyBase, ChainsAndPathsRelativeToTheNamingFile) {
  const auto dir = write_files({{"common/root.yaml", kBase},
                                {"common/mid.yaml", "base: root.yaml\nneedle: {nodes: 11}\n"},
                                {"top.yaml", "base: common/mid.yaml\nstudy: {seed: 9}\n"}});
  const Study s = load_study(dir / "top.yaml");
  EXPECT_EQ(s.seed, 9u);
  EXPECT_EQ(s.trials, 3);
  EXPECT_EQ(s.variants[0].config.needle.nodes, 11);
  EXPECT_EQ(s.variants[1].config.needle.nodes, 7);
  EXPECT_EQ(s.inheritance_comment(), "# base: common/mid.yaml -> root.yaml\n");
}

TEST(StudyBase, CyclesAreRefusedWhereTheyClose) {
  const auto dir = write_files({{"a.yaml", "study: {trials: 2}\nbase: b.yaml\n"},
                                {"b.yaml", "base: a.yaml\n"},
                                {"self.yaml", "base: ./self.yaml\n"}});
  const std::string e = input_error([&] { load_study(dir / "a.yaml"); });
  EXPECT_HAS(e, "b.yaml:1:7: base: 'a.yaml' makes a cycle (");
  EXPECT_HAS(e, "a.yaml -> " + (dir / "b.yaml").string() + " -> " + (dir / "a.yaml").string() + ")");
  EXPECT_HAS(input_error([&] { load_study(dir / "self.yaml"); }), "self.yaml:1:7: base: './self.yaml' makes a cycle");
}

TEST(StudyBase, ErrorsPointAtTheFileThatHoldsTheKey) {
  const auto dir =
      write_files({{"bad_base.yaml", "study: {trials: 2}\nneedle:\n  nodez: 5\n"},
                   {"child_of_bad.yaml", "base: bad_base.yaml\n"},
                   {"good.yaml", kBase},
                   {"bad_child.yaml", "base: good.yaml\n\nneedle: {nodes: -3}\n"},
                   {"missing.yaml", "study: {trials: 2}\nbase: nowhere.yaml\n"},
                   {"empty.yaml", ""},
                   {"child_of_empty.yaml", "base: empty.yaml\n"},
                   {"list.yaml", "base: [good.yaml]\n"},
                   {"bad_variant.yaml", "study: {trials: 2}\nvariants:\n  - {name: x, needle: {nodes: 0}}\n"},
                   {"child_of_bad_variant.yaml", "base: bad_variant.yaml\n"}});
  EXPECT_HAS(input_error([&] { load_study(dir / "child_of_bad.yaml"); }),
             (dir / "bad_base.yaml").string() + ":3:3: needle.nodez: unknown key; did you mean 'nodes'?");
  EXPECT_HAS(input_error([&] { load_study(dir / "bad_child.yaml"); }),
             (dir / "bad_child.yaml").string() + ":3:17: needle.nodes: -3 is out of range");
  EXPECT_HAS(input_error([&] { load_study(dir / "missing.yaml"); }),
             (dir / "missing.yaml").string() + ":2:7: base: no file " + (dir / "nowhere.yaml").string());
  EXPECT_HAS(input_error([&] { load_study(dir / "child_of_empty.yaml"); }),
             (dir / "child_of_empty.yaml").string() + ":1:7: base: " + (dir / "empty.yaml").string() +
                 ": the study file is empty");
  EXPECT_HAS(input_error([&] { load_study(dir / "list.yaml"); }), "list.yaml:1:7: base: expected the path");
  EXPECT_HAS(input_error([&] { load_study(dir / "child_of_bad_variant.yaml"); }),
             (dir / "bad_variant.yaml").string() + ":3:31: variants[0].needle.nodes: 0 is out of range");
}

constexpr const char* kSweepBase =
    "tissue: {material: {young_modulus: 15 kPa}}\n"
    "insertion: {friction_coefficient: 0.3}\n"
    "controller: {kind: iso-constraint}\n";

TEST(StudySweep, ExpandsTheProductFirstAxisOutermost) {
  const Study s = load_text(std::string(kSweepBase) +
                            "variants:\n"
                            "  - name: first\n"
                            "  - sweep:\n"
                            "      name: \"{c}-E{r}-k{k}\"\n"
                            "      variant: {trajectory: {shape: arc}}\n"
                            "      over:\n"
                            "        c: {obj: {controller: {kind: obj-constraint}}, iso: {}}\n"
                            "        r: [0.5, 2]\n"
                            "        k: {lo: 0.2, hi: 5}\n"
                            "      set:\n"
                            "        controller.internal_model.young_modulus_scale: r\n"
                            "        tissue.material.young_modulus: base / r\n"
                            "        insertion.friction_coefficient: base * r\n"
                            "        trajectory.min_curvature: k\n"
                            "        trajectory.max_curvature: k\n"
                            "  - name: last\n");
  std::vector<std::string> names;
  for (const auto& v : s.variants) names.push_back(v.name);
  EXPECT_EQ(names, (std::vector<std::string>{"first", "obj-E0_5-klo", "obj-E0_5-khi", "obj-E2-klo", "obj-E2-khi",
                                             "iso-E0_5-klo", "iso-E0_5-khi", "iso-E2-klo", "iso-E2-khi", "last"}));
  const TrialConfig& c = s.variants[3].config;  // obj-E2-klo
  EXPECT_EQ(c.controller.kind, "obj-constraint");
  EXPECT_EQ(c.controller.internal_model.young_modulus_scale, 2.0);
  EXPECT_EQ(c.tissue.material.young_modulus, 7500.0);  // the belief (x 2) is the base gel, by construction
  EXPECT_EQ(c.insertion.friction_coefficient, 0.3 * 2);
  EXPECT_EQ(c.trajectory.shape, "arc");
  EXPECT_EQ(c.trajectory.min_curvature, 0.2);
  EXPECT_EQ(c.trajectory.max_curvature, 0.2);
  EXPECT_EQ(s.variants[6].config.controller.kind, "iso-constraint");  // iso-E0_5-khi
  EXPECT_EQ(s.variants[6].config.tissue.material.young_modulus, 30e3);
  EXPECT_EQ(s.variants[6].config.trajectory.max_curvature, 5.0);
  EXPECT_EQ(s.variants[9].config.tissue.material.young_modulus, 15e3);  // plain variants untouched
}

TEST(StudySweep, ResolvesAsTheVariantsWrittenOut) {
  const std::string swept = std::string(kSweepBase) +
                            "variants:\n"
                            "  - sweep:\n"
                            "      name: obj-E{r}\n"
                            "      variant: {controller: {kind: obj-constraint}}\n"
                            "      over: {r: [0.75, 1]}\n"
                            "      set: {controller.internal_model.young_modulus_scale: r, "
                            "tissue.material.young_modulus: base / r}\n";
  const std::string written = std::string(kSweepBase) +
                              "variants:\n"
                              "  - {name: obj-E0_75, controller: {kind: obj-constraint, internal_model: "
                              "{young_modulus_scale: 0.75}}, tissue: {material: {young_modulus: 20 kPa}}}\n"
                              "  - {name: obj-E1, controller: {kind: obj-constraint}}\n";
  EXPECT_EQ(load_text(swept).content_hash, load_text(written).content_hash);
}

TEST(StudySweep, ErrorsNameTheSweepKey) {
  const auto sweep = [](const std::string& body) {
    return load_error(std::string(kSweepBase) + "variants:\n  - sweep:\n" + body);
  };
  EXPECT_HAS(sweep("      name: x{r}\n      over: {r: [1, 2]}\n      sett: {}\n"),
             ":8:7: variants[0].sweep.sett: unknown key; did you mean 'set'?");
  EXPECT_HAS(sweep("      name: x\n"), "variants[0].sweep.over: missing");
  EXPECT_HAS(sweep("      name: x{q}\n      over: {r: [1, 2]}\n"), ":6:13: variants[0].sweep.name: {q} names no axis");
  EXPECT_HAS(sweep("      name: x\n      over: {r: [1, 2]}\n"), "the pattern 'x' lacks {r}");
  EXPECT_HAS(sweep("      name: x{r}\n      over: {r: []}\n"),
             ":7:17: variants[0].sweep.over.r: expected a non-empty list");
  EXPECT_HAS(sweep("      name: x{r}\n      over: {r: [1, 2]}\n      set: {needle.nodez: r}\n"),
             ":8:13: variants[0].sweep.set.needle.nodez: not a key of a variant; did you mean 'needle.nodes'?");
  EXPECT_HAS(sweep("      name: x{r}\n      over: {r: [1, 2]}\n      set: {needle.nodes: r + 1}\n"),
             ":8:27: variants[0].sweep.set.needle.nodes: 'r + 1' is not an expression");
  EXPECT_HAS(
      sweep("      name: x{r}\n      over: {r: [1, 2 kPa]}\n      set: {tissue.material.young_modulus: base * r}\n"),
      ":7:21: variants[0].sweep.over.r: '2 kPa' is not a plain number");
  EXPECT_HAS(sweep("      name: x{r}\n      over: {r: [1, 0]}\n      set: {tissue.material.young_modulus: base / r}\n"),
             "divides by it");
  EXPECT_HAS(sweep("      name: x{c}\n      over: {c: {a: {}, b: {}}}\n      set: {needle.nodes: c}\n"),
             "axis 'c' has mappings of variant keys");
  // A value out of range points at the axis value it came from, or at the expression that computed it.
  EXPECT_HAS(sweep("      name: x{r}\n      over: {r: [5, -1]}\n      set: {needle.nodes: r}\n"),
             ":7:21: variants.x-1.needle.nodes: -1 is out of range");
  EXPECT_HAS(
      sweep("      name: x{r}\n      over: {r: [1, -1]}\n      set: {tissue.material.young_modulus: base * r}\n"),
      ":8:44: variants.x-1.tissue.material.young_modulus: -15000 Pa is out of range");
  EXPECT_HAS(sweep("      name: x{c}\n      over: {c: {a: {needle: {nodez: 1}}}}\n"),
             ":7:31: variants.xa.needle.nodez: unknown key");
  EXPECT_HAS(
      load_error(std::string(kSweepBase) + "variants:\n  - name: x1\n  - sweep: {name: 'x{r}', over: {r: [1]}}\n"),
      "duplicate variant name 'x1'");
  EXPECT_HAS(
      load_error(std::string(kSweepBase) + "variants:\n  - sweep: {name: 'x{r}', over: {r: [1]}}\n    name: y\n"),
      "variants[0].sweep: a sweep entry has no other keys");
  EXPECT_HAS(sweep("      name: 'x{r}'\n      over: {r: [a/b]}\n"), "'xa/b' is not a valid variant name");
}

}  // namespace
}  // namespace needlesteer::study
