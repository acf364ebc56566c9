#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "mesh/box_mesh.hpp"
#include "mesh/tet_locator.hpp"
#include "mesh/vtu_writer.hpp"

namespace needlesteer {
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

  const std::string path = (std::filesystem::temp_directory_path() / "needlesteer_state.vtu").string();
  grid.write(path);
  const std::string text = read(path);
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
  std::istringstream disp(text.substr(text.find('>', disp_at) + 1));
  double v;
  int values = 0;
  while (disp >> v) ++values;
  EXPECT_EQ(values, 3 * grid.num_points());
}

}  // namespace
}  // namespace needlesteer
