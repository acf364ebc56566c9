// The model that ships (models/gel_fcn.nsmodel) loads, says how it was made, and steers the
// gel_straight study's fcn variant through a short insertion on a fresh checkout.
#include <gtest/gtest.h>

#include <filesystem>

#include "control/insertion_trial.hpp"
#include "nn/model_file.hpp"
#include "study/study.hpp"

namespace needlesteer {
namespace {

const std::filesystem::path kSource = NEEDLESTEER_SOURCE_DIR;

TEST(ShippedModel, LoadsWithItsProvenance) {
  const nn::ModelFile m = nn::read_model_file(kSource / "models" / "gel_fcn.nsmodel");
  EXPECT_EQ(m.arch.kind, "fcn");
  EXPECT_EQ(m.arch.hidden, (std::vector<int>{512, 512, 512}));
  EXPECT_NE(m.provenance_json.find("needlesteer study studies/dataset_gel.yaml"), std::string::npos);
  EXPECT_NE(m.provenance_json.find("needlesteer train studies/train_gel_fcn.yaml"), std::string::npos);
}

TEST(ShippedModel, SteersAShortGelStraightInsertion) {
  const Study study = load_study(kSource / "studies" / "gel_straight.yaml");
  const VariantSpec* fcn = nullptr;
  for (const VariantSpec& v : study.variants)
    if (v.controller == "fcn") fcn = &v;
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

}  // namespace
}  // namespace needlesteer
