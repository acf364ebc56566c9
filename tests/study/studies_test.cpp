// The shipped studies load (and the ones that inherit or sweep resolve as intended),
// schema/study.md is the generated reference, byte for byte, and docs/cli.md links the SLURM
// job script the cluster test runs.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "study/study.hpp"
#include "study/study_reference.hpp"

namespace needlesteer::study {
namespace {

const std::filesystem::path kSource = NEEDLESTEER_SOURCE_DIR;

TEST(Studies, EveryShippedStudyLoads) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSource / "studies")) {
    if (entry.path().extension() != ".yaml") continue;
    if (entry.path().stem().string().starts_with("train_")) continue;  // training files (tests/learn)
    SCOPED_TRACE(entry.path().string());
    const Study s = load_study(entry.path());
    EXPECT_FALSE(s.variants.empty());
    EXPECT_EQ(s.name, entry.path().stem().string());
    ++n;
  }
  EXPECT_GE(n, 2);  // gel_straight and smoke at least
}

TEST(Studies, SmokeStudyIsSmall) {
  const Study s = load_study(kSource / "studies" / "smoke.yaml");
  EXPECT_LE(s.trials, 4);
  EXPECT_LE(s.variants.at(0).config.trajectory.length, 0.03);
}

// The gel studies state only what differs from gel_straight.yaml; the sweeps' beliefs and worlds
// agree: every obj/iso variant with a belief factor r believes the base gel (world value x r).
TEST(Studies, GelStudiesInheritAndSweepsAgree) {
  const Study straight = load_study(kSource / "studies" / "gel_straight.yaml");
  EXPECT_TRUE(straight.bases.empty());
  for (const char* stem : {"gel_curved", "gel_moving", "gel_skin", "dataset_gel", "mismatch_gel"})
    EXPECT_EQ(load_study(kSource / "studies" / (std::string(stem) + ".yaml")).bases,
              std::vector<std::string>{"gel_straight.yaml"})
        << stem;
  EXPECT_EQ(load_study(kSource / "studies" / "dagger_gel.yaml").inheritance_comment(),
            "# base: dataset_gel.yaml -> gel_straight.yaml\n");

  const TrialConfig& gel = straight.variants.at(0).config;
  const Study mismatch = load_study(kSource / "studies" / "mismatch_gel.yaml");
  EXPECT_EQ(mismatch.variants.size(), 40u);
  int believing = 0, guarded = 0;
  // The learned variants run the shipped model on the studies' coupling, each fcn cell also guarded.
  const auto shipped_model = [](const VariantSpec& v) {
    return v.controller != "fcn" || v.config.controller.model.ends_with("models/gel_fcn.nsmodel");
  };
  for (const VariantSpec& v : mismatch.variants) {
    SCOPED_TRACE(v.name);
    EXPECT_TRUE(shipped_model(v));
    EXPECT_EQ(v.config.insertion.spacing_elements, gel.insertion.spacing_elements);
    guarded += v.config.controller.guard.enabled;
    const InternalModelConfig& m = v.config.controller.internal_model;
    const TissueMaterial& world = v.config.tissue.material;
    if (v.name.ends_with("-matched") || v.controller == "fcn") {
      EXPECT_TRUE(m.matches_world());
      continue;
    }
    EXPECT_EQ(world.young_modulus * m.young_modulus_scale, gel.tissue.material.young_modulus);
    EXPECT_DOUBLE_EQ(v.config.insertion.friction_coefficient * m.friction_scale, gel.insertion.friction_coefficient);
    EXPECT_DOUBLE_EQ(v.config.insertion.shaft_grip * m.friction_scale, gel.insertion.shaft_grip);
    ++believing;
  }
  EXPECT_EQ(believing, 14);
  EXPECT_EQ(guarded, 7);

  const Study steer = load_study(kSource / "studies" / "steerability_gel.yaml");
  EXPECT_EQ(steer.variants.size(), 60u);
  guarded = 0;
  for (const VariantSpec& v : steer.variants) {
    EXPECT_EQ(v.config.trajectory.min_curvature, v.config.trajectory.max_curvature) << v.name;
    EXPECT_TRUE(v.config.controller.internal_model.matches_world()) << v.name;
    EXPECT_TRUE(shipped_model(v)) << v.name;
    EXPECT_EQ(v.config.insertion.spacing_elements, gel.insertion.spacing_elements) << v.name;
    guarded += v.config.controller.guard.enabled;
  }
  EXPECT_EQ(guarded, 15);
  EXPECT_EQ(steer.variants.at(0).name, "obj-k0_2-E5");
  EXPECT_EQ(steer.variants.at(44).name, "fcn-k5-E50");
  EXPECT_EQ(steer.variants.at(59).name, "fcn-guarded-k5-E50");
}

TEST(Studies, GelStraightHas200Trials) { EXPECT_EQ(load_study(kSource / "studies" / "gel_straight.yaml").trials, 200); }

// docs/cli.md's SLURM section links cluster/slurm_array.sh, the script the cluster test submits
// (tests/cluster), instead of a copy that could drift from it.
TEST(Docs, CliPageLinksTheSlurmJobScriptTheClusterTestRuns) {
  const auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  ASSERT_NE(slurp(kSource / "cluster" / "slurm_array.sh").find("sbatch"), std::string::npos)
      << "cluster/slurm_array.sh is missing or empty";
  EXPECT_NE(slurp(kSource / "docs" / "cli.md").find("(../cluster/slurm_array.sh)"), std::string::npos)
      << "docs/cli.md must link ../cluster/slurm_array.sh";
}

TEST(Schema, StudyReferenceIsUpToDate) {
  std::ifstream in(kSource / "schema" / "study.md", std::ios::binary);
  ASSERT_TRUE(in) << "schema/study.md is missing: run `needlesteer schema > schema/study.md`";
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string generated = study_reference_markdown();
  EXPECT_TRUE(ss.str() == generated)
      << "schema/study.md differs from the keys the parser knows: run `needlesteer schema > schema/study.md`";
}

TEST(Schema, ReferenceDocumentsEveryKey) {
  const std::string ref = study_reference_markdown();
  for (const char* key : {"`study.trials`", "`tissue.material.young_modulus`", "`needle.outer_radius`",
                          "`simulation.dt`", "`controller.kind`", "`variants[].name`"})
    EXPECT_NE(ref.find(key), std::string::npos) << key;
  EXPECT_NE(ref.find("| `tissue.material.poisson_ratio` | number | - | `0.45` | in (-1, 0.5) |"), std::string::npos);
}

}  // namespace
}  // namespace needlesteer::study
