// `needlesteer render` on a synthetic database: the still image and the frame sequence are
// written with the asked size, show the palette's colours, are deterministic, and bad
// selections give clear InputErrors.
#include <gtest/gtest.h>
#include <unistd.h>
#include "core/layers.hpp"

#include "core/error.hpp"
#include "report/insertion_view.hpp"
#include "report_fixture.hpp"
#include "report_test_util.hpp"

namespace needlesteer::report {
namespace {

namespace fs = std::filesystem;

fs::path make_db(const std::string& name, int shapes_every) {
  const fs::path d = fs::temp_directory_path() / ("ns_render_" + std::to_string(getpid()));
  fs::create_directories(d);
  test::FixtureStudy s;
  s.name = "gel_straight";
  s.variants = {{"iso", "iso-constraint", test::box_yaml("none", "straight")},
                {"fcn", "fcn", test::box_yaml("none", "straight")}};
  s.trials = 2;
  s.shapes_every = shapes_every;
  test::make_study_db(d / name, s);
  return d / name;
}

TEST(InsertionView, StillImageAndFrames) {
  const fs::path db = make_db("render.sqlite", 20);
  RenderOptions o;
  o.trial = 1;
  o.variant = "fcn";
  o.out = db.parent_path() / "still.png";
  o.frames_dir = db.parent_path() / "frames";
  const auto r = render_insertion(db, o);
  ASSERT_EQ(r.written.size(), 1u + 6u);  // shapes at stored steps 0, 20, 40, 60, 80, 100
  const cv::Mat img = cv::imread(o.out.string());
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 1600);
  EXPECT_EQ(img.rows, 1000);
  const double ink = test::non_white_fraction(img);
  EXPECT_GT(ink, 0.1);  // the tissue box fills much of the view
  EXPECT_LT(ink, 0.9);
  // Target (vermillion), tip path (bluish green), the latest needle (dark blue).
  EXPECT_EQ(test::colours_present(img, {{0, 94, 213}, {115, 158, 0}, {120, 60, 0}}, 6, 30), 3);
  EXPECT_TRUE(fs::exists(o.frames_dir / "frame_0005.png"));
  EXPECT_FALSE(fs::exists(o.frames_dir / "frame_0006.png"));
  const std::string first = test::read_bytes(o.out);
  render_insertion(db, o);
  EXPECT_EQ(first, test::read_bytes(o.out));
}

TEST(InsertionView, ProjectionsDiffer) {
  const fs::path db = make_db("views.sqlite", 25);
  RenderOptions o;
  o.out = db.parent_path() / "xy.png";
  o.view = "xy";
  render_insertion(db, o);
  o.out = db.parent_path() / "yz.png";
  o.view = "yz";
  render_insertion(db, o);
  EXPECT_NE(test::read_bytes(db.parent_path() / "xy.png"), test::read_bytes(db.parent_path() / "yz.png"));
}

TEST(InsertionView, BadSelectionsAreInputErrors) {
  const fs::path db = make_db("bad.sqlite", 0);
  RenderOptions o;
  o.out = db.parent_path() / "bad.png";
  o.variant = "nope";
  EXPECT_THROW(render_insertion(db, o), InputError);
  o.variant = "";
  o.trial = 7;
  EXPECT_THROW(render_insertion(db, o), InputError);
  o.trial = 0;
  o.view = "zz";
  EXPECT_THROW(render_insertion(db, o), InputError);
  o.view = "xz";
  const auto r = render_insertion(db, o);  // no shapes stored: drawn without the needle, said so
  ASSERT_FALSE(r.messages.empty());
  EXPECT_NE(r.messages.front().find("no needle shapes"), std::string::npos);
}

}  // namespace
}  // namespace needlesteer::report
