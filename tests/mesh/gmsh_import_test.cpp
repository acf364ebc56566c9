#include <gmsh.h>
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "mesh/gmsh_import.hpp"

namespace needlesteer::mesh {
namespace {

std::filesystem::path temp_dir() {
  auto d = std::filesystem::temp_directory_path() / ("needlesteer_gmsh_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

// A 2 x 1 x 1 box (mm) meshed by Gmsh, with its x = 0 face in the physical group "clamp".
std::string write_box_msh(bool with_volume) {
  const auto path = temp_dir() / (with_volume ? "box.msh" : "surface.msh");
  GmshSession session;
  gmsh::model::add("box");
  const int vol = gmsh::model::occ::addBox(0, 0, 0, 2, 1, 1);
  gmsh::model::occ::synchronize();
  gmsh::vectorpair faces;
  gmsh::model::getBoundary({{3, vol}}, faces, false, false, false);
  int clamp = -1;
  for (const auto& [dim, tag] : faces) {
    double x, y, z;
    gmsh::model::occ::getCenterOfMass(dim, tag, x, y, z);
    if (std::abs(x) < 1e-9) clamp = tag;
  }
  const int g = gmsh::model::addPhysicalGroup(2, {clamp});
  gmsh::model::setPhysicalName(2, g, "clamp");
  if (with_volume) gmsh::model::addPhysicalGroup(3, {vol});
  gmsh::option::setNumber("Mesh.MeshSizeMax", 0.5);
  gmsh::model::mesh::generate(with_volume ? 3 : 2);
  gmsh::write(path.string());
  return path.string();
}

TEST(GmshImport, ImportsTetsTagsAndScale) {
  const TetMesh mesh = import_gmsh(write_box_msh(true), 1e-3);
  ASSERT_GT(mesh.num_tets(), 10);
  EXPECT_NEAR(mesh.total_volume(), 2e-9, 1e-15);
  for (int e = 0; e < mesh.num_tets(); ++e) ASSERT_GT(mesh.tet_volume(e), 0.0);
  const std::vector<int> clamp = mesh.nodes_with_tag("clamp");
  ASSERT_GE(clamp.size(), 4u);
  for (int id : clamp) EXPECT_NEAR(mesh.nodes[id].x(), 0.0, 1e-12);
  EXPECT_THROW(mesh.tag_id("diaphragm"), InputError);
}

TEST(GmshImport, MissingFileIsAnInputError) {
  try {
    import_gmsh("/nonexistent/liver.msh");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/liver.msh"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos);
  }
}

TEST(GmshImport, SurfaceOnlyMeshHasNoTetrahedra) {
  try {
    import_gmsh(write_box_msh(false));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no tetrahedra"), std::string::npos) << e.what();
  }
}

TEST(GmshImport, GarbageFileIsAnInputError) {
  const auto path = temp_dir() / "garbage.msh";
  std::ofstream(path) << "$MeshFormat\nthis is not a mesh\n";
  EXPECT_THROW(import_gmsh(path.string()), InputError);
}

// The shortest files a reader can meet (an empty .msh, one byte of one): a clear InputError that
// names the file, never a crash or undefined behaviour (the asan preset runs this).
TEST(GmshImport, EmptyAndOneByteFilesAreInputErrorsNamingTheFile) {
  int n = 0;
  for (const std::string& content : {std::string(), std::string("$"), std::string(1, '\0')}) {
    const auto path = temp_dir() / ("short" + std::to_string(n++) + ".msh");
    { std::ofstream(path, std::ios::binary) << content; }
    try {
      import_gmsh(path.string());
      FAIL() << content.size() << "-byte file accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace needlesteer::mesh
