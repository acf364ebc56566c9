// Reading samples from results databases, the split by insertion, and the scalers fitted on the
// training split only.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <map>
#include <set>
#include <string>

#include "core/error.hpp"
#include "core/pose.hpp"
#include "learn/dataset.hpp"
#include "learn/split.hpp"
#include "learn_test_util.hpp"
#include "store/sqlite.hpp"

namespace needlesteer::learn {
namespace {

using testing::make_dataset_db;
using testing::ScratchDir;
using testing::synthetic_geometry;
using testing::synthetic_target_step;
using testing::SyntheticStudy;

std::string error_of(const DataConfig& d, const std::vector<std::filesystem::path>& paths) {
  try {
    load_dataset(d, paths, 1);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Dataset, ReadsTheSelectedTrialsOfEveryDatabaseGroupedByInsertion) {
  ScratchDir dir("learn");
  SyntheticStudy a;
  a.variants = {"along", "normal"};
  a.trials = 4;
  a.samples_per_trial = 10;
  a.statuses = {"done", "done", "failed", "done"};  // trial 2 of each variant failed
  make_dataset_db(dir / "a.sqlite", a);
  SyntheticStudy b;
  b.name = "other";
  b.trials = 3;
  b.samples_per_trial = 5;
  make_dataset_db(dir / "b.sqlite", b);

  DataConfig data;
  const Dataset d = load_dataset(data, {dir / "a.sqlite", dir / "b.sqlite"}, 1);
  EXPECT_EQ(d.rows(), 2 * 3 * 10 + 3 * 5);  // failed trials left out
  ASSERT_EQ(d.insertions.size(), 2u * 3 + 3);
  EXPECT_EQ(d.insertions.front(), (Insertion{0, "along", 0}));
  EXPECT_EQ(d.insertions[3], (Insertion{0, "normal", 0}));
  EXPECT_EQ(d.insertions.back(), (Insertion{1, "expert", 2}));
  EXPECT_TRUE(std::is_sorted(d.insertions.begin(), d.insertions.end()));
  ASSERT_EQ(d.databases.size(), 2u);
  EXPECT_EQ(d.databases[0].content_hash, "hash-synthetic");
  EXPECT_EQ(d.databases[0].study_source_path, "studies/synthetic.yaml");
  EXPECT_EQ(d.databases[0].rows_used, 60);
  EXPECT_EQ(d.databases[1].insertions, 3);
  // Rows of one insertion are contiguous and the outputs are the function of the inputs.
  for (Eigen::Index r = 1; r < d.rows(); ++r)
    EXPECT_GE(d.insertion_of[static_cast<std::size_t>(r)], d.insertion_of[static_cast<std::size_t>(r - 1)]);
  double out[6];
  const Eigen::RowVectorXd row = d.inputs.row(17);
  testing::synthetic_output(row.data(), out);
  for (int c = 0; c < 6; ++c) EXPECT_DOUBLE_EQ(d.outputs(17, c), out[c]);

  data.variants = {"normal"};
  data.statuses = {"failed"};
  EXPECT_EQ(load_dataset(data, {dir / "a.sqlite", dir / "b.sqlite"}, 1).rows(), 10);
}

TEST(Dataset, EveryAndMaxSamplesThinDeterministically) {
  ScratchDir dir("learn");
  SyntheticStudy s;
  s.trials = 6;
  s.samples_per_trial = 10;
  make_dataset_db(dir / "a.sqlite", s);
  DataConfig data;
  data.every = 3;  // rows 0, 3, 6, 9 of each trial
  EXPECT_EQ(load_dataset(data, {dir / "a.sqlite"}, 1).rows(), 6 * 4);
  data.every = 1;
  data.max_samples = 25;
  const Dataset d1 = load_dataset(data, {dir / "a.sqlite"}, 5);
  const Dataset d2 = load_dataset(data, {dir / "a.sqlite"}, 5);
  const Dataset d3 = load_dataset(data, {dir / "a.sqlite"}, 6);
  EXPECT_EQ(d1.rows(), 25);
  EXPECT_EQ(d1.databases[0].rows_used, 25);
  EXPECT_EQ(d1.databases[0].rows_read, 60);
  EXPECT_EQ(d1.inputs, d2.inputs);
  EXPECT_NE(d1.inputs, d3.inputs);
  EXPECT_EQ(static_cast<int>(d1.insertions.size()), d1.insertion_of.back() + 1);
}

// data.label_window: each output is the mean of the raw outputs of its row and the next
// window - 1 rows of the same insertion (fewer at its end), taken before the thinning.
TEST(Dataset, LabelWindowAveragesTheNextOutputsOfTheSameInsertion) {
  ScratchDir dir("learn");
  SyntheticStudy s;
  s.trials = 3;
  s.samples_per_trial = 10;
  make_dataset_db(dir / "a.sqlite", s);
  DataConfig data;
  const Dataset raw = load_dataset(data, {dir / "a.sqlite"}, 1);
  ASSERT_EQ(raw.rows(), 30);
  data.label_window = 4;
  data.every = 2;
  const Dataset w = load_dataset(data, {dir / "a.sqlite"}, 1);
  ASSERT_EQ(w.rows(), 15);
  for (Eigen::Index r = 0; r < w.rows(); ++r) {
    const Eigen::Index trial = r / 5, k = 2 * (r % 5), first = 10 * trial + k;
    const Eigen::Index n = std::min<Eigen::Index>(4, 10 - k);  // rows 8, 9 of a trial: a window of 2
    const Eigen::RowVectorXd mean = raw.outputs.middleRows(first, n).colwise().mean();
    EXPECT_LT((w.outputs.row(r) - mean).norm(), 1e-15 * (1.0 + mean.norm())) << r;
    EXPECT_EQ(w.inputs.row(r), raw.inputs.row(first)) << r;
  }
  EXPECT_GT((w.outputs.row(0) - raw.outputs.row(0)).norm(), 0.0);  // guard: the window changes the label

  // centred: rows k-1 .. k+2 (window 4: (4 - 1) / 2 = 1 before); behind: rows k-3 .. k.
  for (const char* align : {"centred", "behind"}) {
    data.label_align = align;
    const Dataset a = load_dataset(data, {dir / "a.sqlite"}, 1);
    ASSERT_EQ(a.rows(), 15);
    for (Eigen::Index r = 0; r < a.rows(); ++r) {
      const Eigen::Index trial = r / 5, k = 2 * (r % 5);
      const Eigen::Index from = std::string(align) == "centred" ? k - 1 : k - 3;
      const Eigen::Index lo = std::max<Eigen::Index>(0, from), hi = std::min<Eigen::Index>(10, from + 4);
      const Eigen::RowVectorXd mean = raw.outputs.middleRows(10 * trial + lo, hi - lo).colwise().mean();
      EXPECT_LT((a.outputs.row(r) - mean).norm(), 1e-15 * (1.0 + mean.norm())) << align << " " << r;
    }
  }
}

// network.layout needle-frame: each row is nn::layout_input of the stored sample and its label
// (the window's world mean) in that sample's EEF frame; samples without the geometry are refused.
TEST(Dataset, NeedleFrameRowsAreTheLayoutOfTheStoredGeometry) {
  ScratchDir dir("learn");
  SyntheticStudy s;
  s.trials = 3;
  s.samples_per_trial = 8;
  s.geometry = true;
  make_dataset_db(dir / "a.sqlite", s);
  DataConfig data;
  data.label_window = 3;
  const Dataset world = load_dataset(data, {dir / "a.sqlite"}, 1);
  const Dataset local = load_dataset(data, {dir / "a.sqlite"}, 1, nn::InputLayout::kNeedleFrame);
  EXPECT_EQ(local.layout, nn::InputLayout::kNeedleFrame);
  ASSERT_EQ(local.rows(), world.rows());
  ASSERT_EQ(local.inputs.cols(), 21);
  EXPECT_EQ(local.insertion_of, world.insertion_of);
  for (Eigen::Index r = 0; r < local.rows(); ++r) {
    nn::SampleGeometry g;
    g.paper = world.inputs.row(r).transpose();
    g.e_p = g.paper.segment<3>(6);
    g.e_rcm = g.paper.segment<3>(11);
    double geo[9];
    synthetic_geometry(g.paper.data(), geo, geo + 3, geo + 6);
    g.tip_direction = Eigen::Map<const Eigen::Vector3d>(geo);
    g.aim_direction = Eigen::Map<const Eigen::Vector3d>(geo + 3);
    g.entry_point = Eigen::Map<const Eigen::Vector3d>(geo + 6);
    const Eigen::VectorXd x = nn::layout_input(nn::InputLayout::kNeedleFrame, g);
    EXPECT_LT((local.inputs.row(r).transpose() - x).norm(), 1e-14) << r;
    const Eigen::Matrix<double, 6, 1> label = world.outputs.row(r).transpose();
    const auto y = nn::output_to_layout(nn::InputLayout::kNeedleFrame, g.paper.segment<3>(3), label);
    EXPECT_LT((local.outputs.row(r).transpose() - y).norm(), 1e-15) << r;
  }
  EXPECT_GT((local.outputs - world.outputs).norm(), 1e-6);  // guard: the frame changes the labels

  SyntheticStudy old;
  make_dataset_db(dir / "old.sqlite", old);  // no geometry: NULL columns
  try {
    load_dataset(data, {dir / "old.sqlite"}, 1, nn::InputLayout::kNeedleFrame);
    ADD_FAILURE() << "samples without geometry were read in the needle frame";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("old.sqlite"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no needle-frame geometry"), std::string::npos) << e.what();
  }
  EXPECT_EQ(load_dataset(data, {dir / "old.sqlite"}, 1).rows(), 10 * 50);  // the paper layout reads them
}

// network.layout needle-frame-ref: the needle-frame row and then the stored target step in the
// sample's EEF frame; samples without the step (schema 5) are refused.
TEST(Dataset, NeedleFrameRefRowsAddTheStoredTargetStepInTheEefFrame) {
  ScratchDir dir("learn");
  SyntheticStudy s;
  s.trials = 3;
  s.samples_per_trial = 8;
  s.geometry = true;
  s.reference = true;
  make_dataset_db(dir / "a.sqlite", s);
  DataConfig data;
  const Dataset world = load_dataset(data, {dir / "a.sqlite"}, 1);
  const Dataset frame = load_dataset(data, {dir / "a.sqlite"}, 1, nn::InputLayout::kNeedleFrame);
  const Dataset ref = load_dataset(data, {dir / "a.sqlite"}, 1, nn::InputLayout::kNeedleFrameRef);
  ASSERT_EQ(ref.inputs.cols(), 24);
  ASSERT_EQ(ref.rows(), frame.rows());
  EXPECT_EQ(ref.outputs, frame.outputs);
  EXPECT_EQ(ref.inputs.leftCols(21), frame.inputs);
  for (Eigen::Index r = 0; r < ref.rows(); ++r) {
    const Eigen::Matrix<double, 14, 1> in = world.inputs.row(r).transpose();
    const Eigen::Vector3d step = synthetic_target_step(in.data());
    const Mat3 R = so3_exp(in.segment<3>(3));
    EXPECT_LT((R * ref.inputs.row(r).tail<3>().transpose() - step).norm(), 1e-18) << r;
  }
  try {
    load_dataset(data, {dir / "a.sqlite"}, 1, nn::InputLayout::kNeedleFrameRef);  // guard: reads
    SyntheticStudy old = s;
    old.reference = false;
    make_dataset_db(dir / "old.sqlite", old);
    load_dataset(data, {dir / "old.sqlite"}, 1, nn::InputLayout::kNeedleFrameRef);
    ADD_FAILURE() << "samples without the target step were read in the needle-frame-ref layout";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("old.sqlite"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no target motion"), std::string::npos) << e.what();
  }
  EXPECT_EQ(load_dataset(data, {dir / "old.sqlite"}, 1, nn::InputLayout::kNeedleFrame).rows(), 3 * 8);
}

// data.max_end_error keeps the insertions whose expert ended within it of its target.
TEST(Dataset, MaxEndErrorKeepsTheSuccessfulDemonstrations) {
  ScratchDir dir("learn");
  SyntheticStudy s;
  s.trials = 5;
  s.samples_per_trial = 4;
  make_dataset_db(dir / "a.sqlite", s);
  {
    Database db(dir / "a.sqlite", Database::Mode::kReadWrite);
    db.exec("UPDATE trial SET end_tip_error = 1e-3 * trial_index");          // 0, 1, 2, 3, 4 mm
    db.exec("UPDATE trial SET end_tip_error = NULL WHERE trial_index = 1");  // not stored: left out
  }
  DataConfig data;
  data.max_end_error = 2.5e-3;
  const Dataset d = load_dataset(data, {dir / "a.sqlite"}, 1);
  ASSERT_EQ(d.insertions.size(), 2u);
  EXPECT_EQ(d.insertions[0].trial_index, 0);
  EXPECT_EQ(d.insertions[1].trial_index, 2);
  EXPECT_EQ(d.rows(), 8);
  data.max_end_error = 0.0;
  EXPECT_EQ(load_dataset(data, {dir / "a.sqlite"}, 1).rows(), 20);
}

TEST(Dataset, RefusesForeignDatabasesMissingVariantsAndNoSamples) {
  ScratchDir dir("learn");
  make_dataset_db(dir / "a.sqlite", SyntheticStudy{});
  {
    Database foreign(dir / "foreign.sqlite", Database::Mode::kReadWriteCreate);
    foreign.exec("PRAGMA application_id = 42; CREATE TABLE t (x INTEGER);");
  }
  DataConfig data;
  EXPECT_NE(error_of(data, {dir / "foreign.sqlite"}).find("not a needlesteer results database"), std::string::npos);
  EXPECT_NE(error_of(data, {dir / "nope.sqlite"}).find("no such results database"), std::string::npos);
  data.variants = {"expret"};
  EXPECT_NE(error_of(data, {dir / "a.sqlite"}).find("no database has a variant 'expret'; did you mean 'expert'?"),
            std::string::npos);
  data.variants = {};
  data.statuses = {"diverged"};
  EXPECT_NE(error_of(data, {dir / "a.sqlite"}).find("data: no samples"), std::string::npos);
}

TEST(Split, KeepsInsertionsWholeWithTheConfiguredProportions) {
  const std::vector<Part> p = split_insertions(200, SplitConfig{}, 11);
  std::map<Part, int> count;
  for (const Part x : p) ++count[x];
  EXPECT_EQ(count[Part::kTrain], 140);
  EXPECT_EQ(count[Part::kValidation], 30);
  EXPECT_EQ(count[Part::kTest], 30);
  EXPECT_EQ(p, split_insertions(200, SplitConfig{}, 11));  // deterministic from the seed
  EXPECT_NE(p, split_insertions(200, SplitConfig{}, 12));
  const std::vector<Part> q = split_insertions(10, SplitConfig{0.5, 0.3, 0.2}, 1);
  EXPECT_EQ(std::count(q.begin(), q.end(), Part::kValidation), 3);
  EXPECT_EQ(std::count(q.begin(), q.end(), Part::kTest), 2);
  // Tiny: each part still gets one insertion; fewer than 3 cannot be split.
  const std::vector<Part> r = split_insertions(3, SplitConfig{}, 1);
  EXPECT_EQ(std::set<Part>(r.begin(), r.end()).size(), 3u);
  EXPECT_THROW(split_insertions(2, SplitConfig{}, 1), InputError);
}

TEST(Split, PreparedPartsHoldWholeInsertionsAndTheScalerIsFittedOnTrainOnly) {
  // 40 insertions of 1..5 rows each; row values encode their insertion.
  Dataset d;
  std::vector<std::array<double, 20>> rows;
  Rng rng(3);
  for (int i = 0; i < 40; ++i) {
    d.insertions.push_back({0, "v", i});
    const int n = 1 + i % 5;
    for (int k = 0; k < n; ++k) {
      std::array<double, 20> r{};
      for (auto& x : r) x = rng.normal(i, 1.0 + i);
      r[13] = 5.0;  // a constant feature: scale stored as 1
      rows.push_back(r);
      d.insertion_of.push_back(i);
    }
  }
  d.inputs.resize(static_cast<Eigen::Index>(rows.size()), 14);
  d.outputs.resize(static_cast<Eigen::Index>(rows.size()), 6);
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (int c = 0; c < 20; ++c)
      (c < 14 ? d.inputs(static_cast<Eigen::Index>(r), c) : d.outputs(static_cast<Eigen::Index>(r), c - 14)) =
          rows[r][static_cast<std::size_t>(c)];

  const SplitConfig f{0.6, 0.2, 0.2};
  const PreparedData p = prepare_data(d, f, 9);
  const std::vector<Part> parts = split_insertions(40, f, 9);
  EXPECT_EQ(p.insertions[0], 24);
  EXPECT_EQ(p.insertions[1], 8);
  // The hand computation over the training rows: mean and population std (ddof 0).
  std::vector<std::size_t> train;
  for (std::size_t r = 0; r < rows.size(); ++r)
    if (parts[static_cast<std::size_t>(d.insertion_of[r])] == Part::kTrain) train.push_back(r);
  EXPECT_EQ(p.samples(Part::kTrain), static_cast<std::int64_t>(train.size()));
  EXPECT_EQ(p.samples(Part::kTrain) + p.samples(Part::kValidation) + p.samples(Part::kTest),
            static_cast<std::int64_t>(rows.size()));
  for (int c = 0; c < 20; ++c) {
    double sum = 0, sq = 0;
    for (const auto r : train) sum += rows[r][static_cast<std::size_t>(c)];
    const double mean = sum / static_cast<double>(train.size());
    for (const auto r : train) sq += std::pow(rows[r][static_cast<std::size_t>(c)] - mean, 2);
    double sd = std::sqrt(sq / static_cast<double>(train.size()));
    if (c == 13) sd = 1.0;
    const nn::StandardScaler& s = c < 14 ? p.input_scaler : p.output_scaler;
    const int j = c < 14 ? c : c - 14;
    EXPECT_NEAR(s.mean[j], mean, 1e-9 * (1 + std::abs(mean))) << c;
    EXPECT_NEAR(s.scale[j], sd, 1e-9 * sd) << c;
  }
  // The first training row, standardized by hand.
  const PartData& t = p.part(Part::kTrain);
  for (int c = 0; c < 14; ++c)
    EXPECT_FLOAT_EQ(t.inputs(0, c),
                    static_cast<float>((rows[train[0]][static_cast<std::size_t>(c)] - p.input_scaler.mean[c]) /
                                       p.input_scaler.scale[c]));
  // Given scalers are used as they are (identity: standardized = raw).
  Scalers identity;
  identity.input = {Eigen::VectorXd::Zero(14), Eigen::VectorXd::Ones(14)};
  identity.output = {Eigen::VectorXd::Zero(6), Eigen::VectorXd::Ones(6)};
  const PreparedData q = prepare_data(d, f, 9, identity);
  EXPECT_EQ(q.input_scaler.mean, identity.input.mean);
  EXPECT_FLOAT_EQ(q.part(Part::kTrain).outputs(0, 2), static_cast<float>(rows[train[0]][16]));
}

}  // namespace
}  // namespace needlesteer::learn
