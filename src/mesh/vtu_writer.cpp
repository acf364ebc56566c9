#include "mesh/vtu_writer.hpp"
#include "core/layers.hpp"

#include <fstream>
#include <iomanip>

#include "core/error.hpp"

namespace needlesteer::mesh {

int VtuGrid::add_points(const Eigen::VectorXd& xyz) {
  NS_CHECK(xyz.size() % 3 == 0, "VtuGrid::add_points: size not a multiple of 3");
  const int first = num_points();
  points_.insert(points_.end(), xyz.data(), xyz.data() + xyz.size());
  return first;
}

int VtuGrid::add_points(const std::vector<Vec3>& pts) {
  const int first = num_points();
  for (const Vec3& p : pts) points_.insert(points_.end(), {p.x(), p.y(), p.z()});
  return first;
}

void VtuGrid::add_cell(VtuCellType type, const std::vector<int>& point_ids) {
  for (int id : point_ids) NS_CHECK(id >= 0 && id < num_points(), "VtuGrid::add_cell: point id out of range");
  connectivity_.insert(connectivity_.end(), point_ids.begin(), point_ids.end());
  offsets_.push_back(static_cast<int>(connectivity_.size()));
  types_.push_back(static_cast<int>(type));
}

void VtuGrid::add_tets(const std::vector<Tet>& tets, int point_offset) {
  for (const Tet& t : tets)
    add_cell(VtuCellType::kTetra, {t[0] + point_offset, t[1] + point_offset, t[2] + point_offset, t[3] + point_offset});
}

void VtuGrid::add_polyline(int first_point, int count) {
  std::vector<int> ids(count);
  for (int i = 0; i < count; ++i) ids[i] = first_point + i;
  add_cell(VtuCellType::kPolyLine, ids);
}

void VtuGrid::add_vertices(int first_point, int count) {
  for (int i = 0; i < count; ++i) add_cell(VtuCellType::kVertex, {first_point + i});
}

void VtuGrid::add_point_data(const std::string& name, int components, const Eigen::VectorXd& values) {
  NS_CHECK(values.size() == static_cast<Eigen::Index>(components) * num_points(),
           "VtuGrid::add_point_data: size != components * points for " + name);
  point_data_.push_back({name, components, std::vector<double>(values.data(), values.data() + values.size())});
}

void VtuGrid::add_cell_data(const std::string& name, int components, const Eigen::VectorXd& values) {
  NS_CHECK(values.size() == static_cast<Eigen::Index>(components) * num_cells(),
           "VtuGrid::add_cell_data: size != components * cells for " + name);
  cell_data_.push_back({name, components, std::vector<double>(values.data(), values.data() + values.size())});
}

void VtuGrid::merge_arrays(std::vector<Array>& mine, int my_count, const std::vector<Array>& theirs, int their_count) {
  for (Array& a : mine) {
    const Array* match = nullptr;
    for (const Array& b : theirs)
      if (b.name == a.name && b.components == a.components) match = &b;
    if (match) a.values.insert(a.values.end(), match->values.begin(), match->values.end());
    else a.values.resize(a.values.size() + static_cast<std::size_t>(a.components) * their_count, 0.0);
  }
  for (const Array& b : theirs) {
    bool present = false;
    for (const Array& a : mine) present = present || (a.name == b.name && a.components == b.components);
    if (present) continue;
    Array a{b.name, b.components, std::vector<double>(static_cast<std::size_t>(b.components) * my_count, 0.0)};
    a.values.insert(a.values.end(), b.values.begin(), b.values.end());
    mine.push_back(std::move(a));
  }
}

void VtuGrid::append(const VtuGrid& other) {
  const int shift = num_points(), my_points = num_points(), my_cells = num_cells();
  points_.insert(points_.end(), other.points_.begin(), other.points_.end());
  const int conn0 = static_cast<int>(connectivity_.size());
  for (int id : other.connectivity_) connectivity_.push_back(id + shift);
  for (int off : other.offsets_) offsets_.push_back(off + conn0);
  types_.insert(types_.end(), other.types_.begin(), other.types_.end());
  merge_arrays(point_data_, my_points, other.point_data_, other.num_points());
  merge_arrays(cell_data_, my_cells, other.cell_data_, other.num_cells());
}

void VtuGrid::write(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot open the .vtu file for writing");
  out << std::setprecision(10);
  auto write_arrays = [&](const char* tag, const std::vector<Array>& arrays) {
    out << "      <" << tag << ">\n";
    for (const Array& a : arrays) {
      out << "        <DataArray type=\"Float64\" Name=\"" << a.name << "\" NumberOfComponents=\"" << a.components
          << "\" format=\"ascii\">\n";
      for (double v : a.values) out << v << ' ';
      out << "\n        </DataArray>\n";
    }
    out << "      </" << tag << ">\n";
  };
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <UnstructuredGrid>\n"
      << "    <Piece NumberOfPoints=\"" << num_points() << "\" NumberOfCells=\"" << num_cells() << "\">\n";
  write_arrays("PointData", point_data_);
  write_arrays("CellData", cell_data_);
  out << "      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (double v : points_) out << v << ' ';
  out << "\n        </DataArray>\n      </Points>\n      <Cells>\n"
      << "        <DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (int v : connectivity_) out << v << ' ';
  out << "\n        </DataArray>\n        <DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (int v : offsets_) out << v << ' ';
  out << "\n        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (int v : types_) out << v << ' ';
  out << "\n        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  if (!out) throw InputError(path, "error while writing the .vtu file");
}

VtuGrid VtuGrid::from_tissue(const TetMesh& mesh, const Eigen::VectorXd& x) {
  NS_CHECK(x.size() == 3 * mesh.num_nodes(), "VtuGrid::from_tissue: x size != 3 * nodes");
  VtuGrid g;
  const int first = g.add_points(x);
  g.add_tets(mesh.tets, first);
  Eigen::VectorXd u(x.size());
  for (int i = 0; i < mesh.num_nodes(); ++i) u.segment<3>(3 * i) = x.segment<3>(3 * i) - mesh.nodes[i];
  g.add_point_data("displacement", 3, u);
  return g;
}

VtuGrid VtuGrid::from_polyline(const std::vector<Vec3>& pts) {
  VtuGrid g;
  const int first = g.add_points(pts);
  if (pts.size() >= 2) g.add_polyline(first, static_cast<int>(pts.size()));
  return g;
}

VtuGrid VtuGrid::from_points(const std::vector<Vec3>& pts) {
  VtuGrid g;
  const int first = g.add_points(pts);
  g.add_vertices(first, static_cast<int>(pts.size()));
  return g;
}

}  // namespace needlesteer::mesh
