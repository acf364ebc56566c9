// The models that ship (models/gel_fcn.nsmodel, models/liver_rfcn.nsmodel) load, say how they
// were made, and steer their study's learned variant through a short insertion on a fresh
// checkout.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <algorithm>
#include <filesystem>
#include <string>

#include "control/insertion_trial.hpp"
#include "nn/model_file.hpp"
#include "study/study.hpp"

namespace needlesteer::study {
namespace {

const std::filesystem::path kSource = NEEDLESTEER_SOURCE_DIR;

/// models/<scenario>_<kind>.nsmodel, after checking that its provenance names the dataset study
/// and the training file that made it.
nn::ModelFile shipped_model(const std::string& scenario, const std::string& kind) {
  const nn::ModelFile m = nn::read_model_file(kSource / "models" / (scenario + "_" + kind + ".nsmodel"));
  EXPECT_EQ(nn::network_kind_name(m.arch.kind), kind);
  EXPECT_NE(m.provenance_json.find("needlesteer study studies/dataset_" + scenario + ".yaml"), std::string::npos);
  EXPECT_NE(m.provenance_json.find("needlesteer train studies/train_" + scenario + "_" + kind + ".yaml"),
            std::string::npos);
  return m;
}

/// The study's first variant driven by that controller kind, or null.
const VariantSpec* variant_driven_by(const Study& study, const std::string& controller) {
  for (const VariantSpec& v : study.variants)
    if (v.controller == controller) return &v;
  return nullptr;
}

TEST(ShippedModel, LoadsWithItsProvenance) {
  const nn::ModelFile m = shipped_model("gel", "fcn");
  EXPECT_EQ(m.arch.hidden, (std::vector<int>{256, 256, 256}));  // studies/train_gel_fcn.yaml
}

TEST(ShippedModel, SteersAShortGelStraightInsertion) {
  const Study study = load_study(kSource / "studies" / "gel_straight.yaml");
  const VariantSpec* fcn = variant_driven_by(study, "fcn");
  ASSERT_NE(fcn, nullptr) << "gel_straight.yaml has no fcn variant";
  TrialConfig c = fcn->config;
  c.trajectory.length = 0.02;  // 10 s of the 50 s insertion
  auto program = make_trial_program(c, (kSource / "studies").string());
  StopFlag stop{false};
  const TrialResult r = program->run(0, trial_seed(study.seed, 0), stop);
  ASSERT_EQ(r.status, TrialStatus::kDone) << r.reason;
  ASSERT_FALSE(r.steps.empty());
  const StepSample& end = r.steps.back();
  EXPECT_GT(end.depth, 0.018);       // it inserts
  EXPECT_LT(end.tip_error, 0.3e-3);  // and stays near the path (measured 0.09 mm at 2 cm; open loop 0.75 mm at 10 cm)
}

TEST(ShippedModel, LiverModelLoadsWithItsProvenance) {
  const nn::ModelFile m = shipped_model("liver", "rfcn");
  EXPECT_EQ(m.arch.input_size, 21);  // the needle-frame layout
}

// liver_respiration's trial 0 under the rfcn, the UR3e and respiration: through the abdominal
// wall and 10 mm into the breathing liver (the liver surface is about 35 mm from the skin).
TEST(ShippedModel, SteersTheLiverStudyThroughTheWallIntoTheBreathingLiver) {
  const Study study = load_study(kSource / "studies" / "liver_respiration.yaml");
  const VariantSpec* rfcn = variant_driven_by(study, "rfcn");
  ASSERT_NE(rfcn, nullptr) << "liver_respiration.yaml has no rfcn variant";
  const InsertionModel model(rfcn->config, (kSource / "studies").string());
  InsertionRun run(model, 0, trial_seed(study.seed, 0));
  StepSample last;
  double worst = 0;
  while (run.depth() < 0.030 && !run.finished()) {  // 5 mm into the liver (the test command's time)
    last = run.step();
    if (run.time() > 1.0) worst = std::max(worst, last.tip_error);  // it starts 2 mm before the skin
  }
  EXPECT_GT(last.depth, 0.029);
  EXPECT_GT(last.n_constraints, 1);  // the tissue holds the shaft
  // Measured 1.80 mm (at 8.5 s, 19.7 mm deep, crossing the gap), where its expert obj-constraint
  // is 1.78 mm off (at 8.4 s); the one-breath model 1.79 mm; on viscous friction 0.85 mm. The
  // former paper-layout rfcn was 0.2 rad off at 8 s, still in the wall, and 86 mm off at its end.
  EXPECT_LT(worst, 2.5e-3);
}

}  // namespace
}  // namespace needlesteer::study
