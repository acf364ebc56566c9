#pragma once
#include "core/layers.hpp"
// VTK unstructured grid (.vtu, XML, ascii) for ParaView: points, cells of mixed kinds
// (tets for tissue, polylines for the needle and trajectory, vertices for constraint points),
// point and cell data arrays. Grids can be appended into one (arrays missing in one part are
// zero-filled), so a whole simulation state fits in one file, or write one file per part.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/pose.hpp"
#include "mesh/tet_mesh.hpp"

namespace needlesteer::mesh {

enum class VtuCellType : int { kVertex = 1, kPolyLine = 4, kTriangle = 5, kTetra = 10 };

class VtuGrid {
 public:
  /// Appends points ((3k) m, node-major); returns the index of the first one.
  int add_points(const Eigen::VectorXd& xyz);
  int add_points(const std::vector<Vec3>& pts);
  /// Cells referencing point indices (absolute, i.e. including the offset from add_points).
  void add_cell(VtuCellType type, const std::vector<int>& point_ids);
  void add_tets(const std::vector<Tet>& tets, int point_offset);
  void add_polyline(int first_point, int count);
  void add_vertices(int first_point, int count);
  /// Point data: `values` has (components * num_points()) entries, point-major.
  /// Must be called after all points are added (or the grid appended later is zero-filled).
  void add_point_data(const std::string& name, int components, const Eigen::VectorXd& values);
  void add_cell_data(const std::string& name, int components, const Eigen::VectorXd& values);
  /// Appends another grid (its point ids shifted; arrays merged by name, missing ones zero).
  void append(const VtuGrid& other);

  int num_points() const { return static_cast<int>(points_.size() / 3); }
  int num_cells() const { return static_cast<int>(types_.size()); }

  /// Writes the grid; InputError when the file cannot be opened.
  void write(const std::string& path) const;

  /// Tissue mesh at node positions x ((3n) m) with a "displacement" point array x - X0.
  static VtuGrid from_tissue(const TetMesh& mesh, const Eigen::VectorXd& x);
  /// A polyline through the points (needle nodes, trajectory samples).
  static VtuGrid from_polyline(const std::vector<Vec3>& pts);
  /// Isolated points (constraint points).
  static VtuGrid from_points(const std::vector<Vec3>& pts);

 private:
  struct Array {
    std::string name;
    int components = 1;
    std::vector<double> values;
  };
  static void merge_arrays(std::vector<Array>& mine, int my_count, const std::vector<Array>& theirs, int their_count);

  std::vector<double> points_;
  std::vector<int> connectivity_, offsets_, types_;
  std::vector<Array> point_data_, cell_data_;
};

}  // namespace needlesteer::mesh
