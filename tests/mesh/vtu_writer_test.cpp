#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "mesh/box_mesh.hpp"
#include "mesh/tet_locator.hpp"
#include "mesh/vtu_writer.hpp"

namespace needlesteer::mesh {
namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(VtuWriter, WholeStateInOneFile) {
  const TetMesh mesh = make_box_mesh(MeshConfig{});
  Eigen::VectorXd x = flatten_positions(mesh.nodes);
  x[1] += 0.001;
  VtuGrid grid = VtuGrid::from_tissue(mesh, x);
  const std::vector<Vec3> needle{{-0.01, 0, 0}, {0.0, 0, 0}, {0.01, 0, 0}, {0.02, 0, 0}};
  grid.append(VtuGrid::from_polyline(needle));
  grid.append(VtuGrid::from_points({{0.01, 0, 0}, {0.02, 0, 0}}));
  ASSERT_EQ(grid.num_points(), mesh.num_nodes() + 6);
  ASSERT_EQ(grid.num_cells(), mesh.num_tets() + 1 + 2);

  // A name of this process's own: two test runs on one machine do not write the same file.
  const std::string path =
      (std::filesystem::temp_directory_path() / ("needlesteer_state_" + std::to_string(::getpid()) + ".vtu")).string();
  grid.write(path);
  const std::string text = read(path);
  std::filesystem::remove(path);
  // XML-ish: balanced tags, one piece with the right counts.
  EXPECT_EQ(text.rfind("<?xml", 0), 0u);
  for (const char* tag : {"VTKFile", "UnstructuredGrid", "Piece", "Points", "Cells", "PointData", "CellData"})
    EXPECT_EQ(count(text, std::string("<") + tag + ">") + count(text, std::string("<") + tag + " "),
              count(text, std::string("</") + tag + ">"))
        << tag;
  EXPECT_EQ(count(text, "<DataArray"), count(text, "</DataArray>"));
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, std::regex("NumberOfPoints=\"(\\d+)\" NumberOfCells=\"(\\d+)\"")));
  EXPECT_EQ(std::stoi(m[1]), mesh.num_nodes() + 6);
  EXPECT_EQ(std::stoi(m[2]), mesh.num_tets() + 3);
  // The types array: tets (10), one polyline (4), two vertices (1).
  const auto types_at = text.find("Name=\"types\"");
  ASSERT_NE(types_at, std::string::npos);
  std::istringstream types(text.substr(text.find('>', types_at) + 1));
  int t, tets = 0, lines = 0, verts = 0;
  for (int i = 0; i < grid.num_cells() && (types >> t); ++i) (t == 10 ? tets : t == 4 ? lines : verts) += 1;
  EXPECT_EQ(tets, mesh.num_tets());
  EXPECT_EQ(lines, 1);
  EXPECT_EQ(verts, 2);
  // The displacement array covers all points (zero-filled for needle and constraint points).
  const auto disp_at = text.find("Name=\"displacement\"");
  ASSERT_NE(disp_at, std::string::npos);
  // Its values: node 0 moved 1 mm along y, every other point not at all.
  std::istringstream disp(text.substr(text.find('>', disp_at) + 1));
  std::vector<double> u;
  for (double v; disp >> v;) u.push_back(v);
  ASSERT_EQ(static_cast<int>(u.size()), 3 * grid.num_points());
  EXPECT_NEAR(u[1], 1e-3, 1e-12);  // written with 10 significant digits
  for (std::size_t i = 0; i < u.size(); ++i) {
    if (i != 1) {
      EXPECT_EQ(u[i], 0.0) << i;
    }
  }
  // The points: the tissue's moved node 0, then the needle polyline and the two constraint points.
  const auto points_at = text.find("<Points>");
  ASSERT_NE(points_at, std::string::npos);
  std::istringstream pts(text.substr(text.find('>', text.find("<DataArray", points_at)) + 1));
  std::vector<double> p;
  for (double v; pts >> v;) p.push_back(v);
  ASSERT_EQ(static_cast<int>(p.size()), 3 * grid.num_points());
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(p[a], mesh.nodes[0][a] + (a == 1 ? 1e-3 : 0.0), 1e-11) << a;
  const std::size_t needle0 = 3 * static_cast<std::size_t>(mesh.num_nodes());
  const std::vector<double> tail{-0.01, 0, 0, 0.0, 0, 0, 0.01, 0, 0, 0.02, 0, 0, 0.01, 0, 0, 0.02, 0, 0};
  for (std::size_t i = 0; i < tail.size(); ++i) EXPECT_NEAR(p[needle0 + i], tail[i], 1e-15) << i;
}

}  // namespace
}  // namespace needlesteer::mesh
