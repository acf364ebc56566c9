// The mesh-convergence figure (issue 28) on a synthetic database: which variants make a mesh
// series, the element size, the measurement (the same as `verify --only convergence` makes on
// the same steps: measure_at_depth), the plotted differences and the observed order.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <cmath>

#include "core/depth_measurement.hpp"
#include "report/fig_convergence.hpp"
#include "report/figure_set.hpp"
#include "report_fixture.hpp"
#include "report_test_util.hpp"

namespace needlesteer::report {
namespace {

namespace fs = std::filesystem;
using test::num;

struct Mesh {
  int cells_x, cells_y, cells_z;
};
constexpr Mesh kMeshes[] = {{6, 2, 2}, {9, 3, 3}, {12, 4, 4}, {15, 5, 5}};

double element_size(const Mesh& m) {
  return std::cbrt(6.0 * std::sqrt(2.0) * 0.12 * 0.08 * 0.08 / (6.0 * m.cells_x * m.cells_y * m.cells_z));
}

std::string variant_yaml(const Mesh& m, const std::string& controller) {
  return "tissue:\n  mesh:\n    source: box\n    size: [0.12, 0.08, 0.08]\n    origin: [0, -0.04, -0.04]\n"
         "    cells_x: " +
         std::to_string(m.cells_x) + "\n    cells_y: " + std::to_string(m.cells_y) +
         "\n    cells_z: " + std::to_string(m.cells_z) +
         "\ntrajectory:\n  shape: straight\ncontroller:\n  kind: " + controller + "\n";
}

// A trial's steps on a mesh of size h: 10 mm/s of depth; the tip's x grows like 1/h, its y
// like h^2, the force jitters from step to step and grows with h.
std::vector<StepSample> synthetic_steps(double h, int controller) {
  std::vector<StepSample> out;
  for (int i = 0; i <= 560; ++i) {
    StepSample s;
    s.step = i;
    s.t = 0.02 * i;
    s.depth = 0.01 * s.t;
    s.tip = Vec3(s.depth + 2e-6 / h, 0.007 + 3.0 * h * h + 1e-4 * controller, -1e-4 * s.t);
    s.base_force = Vec3(0.3 + 2.0 * h + 0.02 * ((i % 3) - 1), 0.01 * std::sin(i), 0.0);
    out.push_back(s);
  }
  return out;
}

void make_convergence_db(const fs::path& p, bool second_finest_diverged = false) {
  test::make_empty_db(p);
  test::Sqlite db(p);
  db.exec("BEGIN");
  db.exec(
      "INSERT INTO study(id,name,source_path,yaml,resolved_yaml,content_hash,trials,seed,program_version,"
      "git_revision,host,threads,created_at) VALUES (1,'convergence_gel','studies/convergence_gel.yaml','','','h',1,1,"
      "'0.1.0','test','host',1,'2024-01-01T00:00:00Z')");
  const char* controllers[] = {"open-loop", "iso-constraint"};
  int id = 0;
  for (int c = 0; c < 2; ++c)
    for (const Mesh& m : kMeshes) {
      ++id;
      const std::string name =
          std::string(controllers[c]) + "-" + std::to_string(6 * m.cells_x * m.cells_y * m.cells_z);
      db.exec("INSERT INTO variant(id,study_id,idx,name,controller,overrides_yaml,resolved_yaml) VALUES (" +
              std::to_string(id) + ",1," + std::to_string(id - 1) + ",'" + name + "','" + controllers[c] + "','','" +
              variant_yaml(m, controllers[c]) + "')");
      const bool diverged = second_finest_diverged && &m == &kMeshes[2];
      db.exec("INSERT INTO trial(id,variant_id,trial_index,seed,status,n_steps,wall_s) VALUES (" + std::to_string(id) +
              "," + std::to_string(id) + ",0,1,'" + (diverged ? "diverged" : "done") + "',561,1.5)");
      for (const StepSample& s : synthetic_steps(element_size(m), c))
        db.exec("INSERT INTO step(trial_id,step,t,tip_x,tip_y,tip_z,depth,force_x,force_y,force_z) VALUES (" +
                std::to_string(id) + "," + std::to_string(s.step) + "," + num(s.t) + "," + num(s.tip.x()) + "," +
                num(s.tip.y()) + "," + num(s.tip.z()) + "," + num(s.depth) + "," + num(s.base_force.x()) + "," +
                num(s.base_force.y()) + "," + num(s.base_force.z()) + ")");
    }
  db.exec("COMMIT");
}

double cell(const std::map<std::string, std::string>& row, const std::string& key) { return std::stod(row.at(key)); }

// The CSV holds 10 significant digits.
void expect_csv(const std::map<std::string, std::string>& row, const std::string& key, double v) {
  EXPECT_NEAR(cell(row, key), v, 1e-9 * std::abs(v) + 1e-12) << key;
}

TEST(ConvergenceFigure, MeasuresAsVerifyDoesAndPlotsTheDifferencesToTheFinestMesh) {
  const fs::path dir = test::scratch_dir("ns_convergence", "figure");
  make_convergence_db(dir / "convergence_gel.sqlite");
  FigureOptions opt;
  opt.out_dir = dir / "figures";
  opt.only = {"convergence"};
  const FigureReport rep = make_figures({dir / "convergence_gel.sqlite"}, opt);
  ASSERT_EQ(rep.drawn, 1) << (rep.messages.empty() ? "" : rep.messages[0]);
  ASSERT_TRUE(fs::exists(opt.out_dir / "convergence.png"));
  const cv::Mat img = cv::imread((opt.out_dir / "convergence.png").string());
  EXPECT_GT(test::non_white_fraction(img), 0.02);

  const auto rows = test::read_csv(opt.out_dir / "convergence.csv");
  ASSERT_EQ(rows.size(), 8u);  // 2 controllers x 4 meshes
  const char* controllers[] = {"open-loop", "iso-constraint"};
  for (int c = 0; c < 2; ++c) {
    // The finest mesh's measurement, as the verify group makes it from the same steps.
    const auto finest_steps = synthetic_steps(element_size(kMeshes[3]), c);
    const DepthMeasurement f10 = measure_at_depth(finest_steps, 0.10);
    const DepthMeasurement f5 = measure_at_depth(finest_steps, 0.05);
    for (int k = 0; k < 4; ++k) {
      const Mesh& m = kMeshes[k];
      const std::string variant =
          std::string(controllers[c]) + "-" + std::to_string(6 * m.cells_x * m.cells_y * m.cells_z);
      SCOPED_TRACE(variant);
      // Series in the controllers' display order (iso-constraint first), each coarsest first.
      const auto& row = rows[static_cast<size_t>(4 * (1 - c) + k)];
      ASSERT_EQ(row.at("variant"), variant);
      EXPECT_EQ(row.at("controller"), controllers[c]);
      EXPECT_EQ(std::stoi(row.at("tets")), 6 * m.cells_x * m.cells_y * m.cells_z);
      const double h = element_size(m);
      expect_csv(row, "h_mm", 1e3 * h);
      const auto steps = synthetic_steps(h, c);
      const DepthMeasurement at[2] = {measure_at_depth(steps, 0.05), measure_at_depth(steps, 0.10)};
      EXPECT_NEAR(at[1].step, 500, 1);  // depth 0.01 * t reaches 10 cm at t = 10 s
      expect_csv(row, "tip_x_10cm_mm", 1e3 * at[1].tip.x());
      expect_csv(row, "tip_y_10cm_mm", 1e3 * at[1].tip.y());
      expect_csv(row, "tip_z_5cm_mm", 1e3 * at[0].tip.z());
      expect_csv(row, "force_5cm_n", at[0].force);
      expect_csv(row, "force_10cm_n", at[1].force);
      expect_csv(row, "tip_end_x_mm", 1e3 * steps.back().tip.x());
      // The differences to the finest mesh.
      expect_csv(row, "d_tip_axial_10cm_mm", 1e3 * std::abs(at[1].tip.x() - f10.tip.x()));
      expect_csv(row, "d_tip_lateral_10cm_mm",
                 1e3 * std::hypot(at[1].tip.y() - f10.tip.y(), at[1].tip.z() - f10.tip.z()));
      expect_csv(row, "d_force_5cm_rel", std::abs(at[0].force - f5.force) / f5.force);
      expect_csv(row, "d_force_10cm_rel", std::abs(at[1].force - f10.force) / f10.force);
    }
  }
  // The mean over the window of a jitter of period 3 is not one step's value.
  const auto steps = synthetic_steps(element_size(kMeshes[0]), 0);
  EXPECT_NE(measure_at_depth(steps, 0.10).force, steps[500].base_force.norm());
  const auto orders = test::read_csv(opt.out_dir / "convergence_orders.csv");
  ASSERT_EQ(orders.size(), 8u);  // 2 controllers x 4 quantities
  for (const auto& o : orders) EXPECT_EQ(o.at("levels"), "3");
}

TEST(ConvergenceFigure, ObservedOrderIsTheLeastSquaresSlopeOverTheCoarserMeshes) {
  ConvergenceSeries s{"study", "open-loop", {}};
  const double hs[] = {0.02, 0.015, 0.01, 0.0075, 0.005};
  for (double h : hs) {
    ConvergenceLevel l;
    l.status = "done";
    l.h = h;
    l.at[0].force = 1.0;
    l.at[1].force = 1.0;
    l.at[1].tip = Vec3::Zero();
    l.tets = static_cast<int>(1.0 / h);
    s.levels.push_back(l);
  }
  // Differences to the finest of exactly 0.3 h^2 (m): order 2, no scatter.
  for (std::size_t i = 0; i + 1 < s.levels.size(); ++i) s.levels[i].at[1].tip.y() = 0.3 * hs[i] * hs[i];
  const ObservedOrder o = observed_order(s, ConvergenceQuantity::kTipLateral10);
  EXPECT_EQ(o.levels, 4);
  EXPECT_NEAR(o.order, 2.0, 1e-12);
  EXPECT_NEAR(o.std_error, 0.0, 1e-9);
  // A zero difference has no logarithm: left out; the forces are all equal here.
  EXPECT_EQ(observed_order(s, ConvergenceQuantity::kForce5).levels, 0);
  EXPECT_TRUE(std::isnan(observed_order(s, ConvergenceQuantity::kForce5).order));
  // Scatter shows in the standard error.
  s.levels[1].at[1].tip.y() *= 2.0;
  EXPECT_GT(observed_order(s, ConvergenceQuantity::kTipLateral10).std_error, 0.1);
  // A run that did not finish has no difference.
  s.levels[0].status = "diverged";
  EXPECT_TRUE(std::isnan(s.difference(0, ConvergenceQuantity::kTipLateral10)));
  EXPECT_EQ(observed_order(s, ConvergenceQuantity::kTipLateral10).levels, 3);
}

TEST(ConvergenceFigure, AStudyOnOneMeshIsNoSeriesAndAnUnfinishedRunIsShownAsSuch) {
  const fs::path dir = test::scratch_dir("ns_convergence", "absent");
  test::FixtureStudy s;
  s.variants = {{"iso", "iso-constraint", test::box_yaml("none", "straight")},
                {"obj", "obj-constraint", test::box_yaml("none", "straight")}};
  test::make_study_db(dir / "gel_straight.sqlite", s);
  FigureOptions opt;
  opt.out_dir = dir / "figures";
  opt.only = {"convergence"};
  const FigureReport rep = make_figures({dir / "gel_straight.sqlite"}, opt);
  EXPECT_EQ(rep.drawn, 0);
  ASSERT_FALSE(rep.messages.empty());
  EXPECT_NE(rep.messages.back().find("convergence: absent"), std::string::npos) << rep.messages.back();

  // The second-finest run diverged: its row says so and has no differences; the order uses the rest.
  make_convergence_db(dir / "convergence_gel.sqlite", true);
  const FigureReport rep2 = make_figures({dir / "convergence_gel.sqlite"}, opt);
  ASSERT_EQ(rep2.drawn, 1);
  const auto rows = test::read_csv(opt.out_dir / "convergence.csv");
  ASSERT_EQ(rows.size(), 8u);
  EXPECT_EQ(rows[2].at("variant"), "iso-constraint-1152");
  EXPECT_EQ(rows[2].at("status"), "diverged");
  EXPECT_EQ(rows[2].at("d_force_10cm_rel"), "");
  const auto orders = test::read_csv(opt.out_dir / "convergence_orders.csv");
  EXPECT_EQ(orders[0].at("levels"), "2");
  EXPECT_EQ(orders[0].at("finest_two_difference"), "");
}

}  // namespace
}  // namespace needlesteer::report
