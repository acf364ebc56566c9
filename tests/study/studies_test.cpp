// The shipped studies load, schema/study.md is the generated reference, byte for byte, and the
// README shows the SLURM job script the cluster test runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "study/study.hpp"
#include "study/study_reference.hpp"

namespace needlesteer {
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

TEST(Studies, GelStraightHas200Trials) {
  EXPECT_EQ(load_study(kSource / "studies" / "gel_straight.yaml").trials, 200);
}

// The README's SLURM section shows cluster/slurm_array.sh, the script the cluster test submits
// (tests/cluster), verbatim.
TEST(Docs, ReadmeShowsTheSlurmJobScriptTheClusterTestRuns) {
  const auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  const std::string script = slurp(kSource / "cluster" / "slurm_array.sh");
  ASSERT_NE(script.find("sbatch"), std::string::npos) << "cluster/slurm_array.sh is missing or empty";
  EXPECT_NE(slurp(kSource / "README.md").find("```bash\n" + script + "```\n"), std::string::npos)
      << "README.md must quote cluster/slurm_array.sh verbatim in a ```bash block";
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
}  // namespace needlesteer
