#include "control/state_vtu.hpp"
#include "core/layers.hpp"

#include <system_error>

#include "core/error.hpp"
#include "mesh/vtu_writer.hpp"

namespace needlesteer::control {

std::vector<std::filesystem::path> write_state_vtu(const std::filesystem::path& dir, const std::string& stem,
                                                   const InsertionRun& run) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir.string(), "cannot create the output folder: " + ec.message());
  const SimState& s = run.state();
  std::vector<std::filesystem::path> paths;
  auto write = [&](const VtuGrid& g, const char* part) {
    paths.push_back(dir / (stem + "_" + part + ".vtu"));
    g.write(paths.back().string());
  };
  write(VtuGrid::from_tissue(run.simulator().model().tissue().mesh(), s.tissue.x), "tissue");
  write(VtuGrid::from_polyline(s.needle.x), "needle");

  const auto& views = run.simulator().constraint_points();
  std::vector<Vec3> pts;
  Eigen::VectorXd kind(static_cast<Eigen::Index>(views.size()));
  for (size_t i = 0; i < views.size(); ++i) {
    pts.push_back(views[i].tissue_point);
    kind[static_cast<Eigen::Index>(i)] = static_cast<double>(views[i].kind);  // 0 contact, 1 tip, 2 shaft
  }
  VtuGrid constraints = VtuGrid::from_points(pts);
  constraints.add_point_data("kind", 1, kind);
  write(constraints, "constraints");

  std::vector<Vec3> path;
  run.trajectory().polyline(s.tissue.x, path);
  write(VtuGrid::from_polyline(path), "trajectory");
  return paths;
}

}  // namespace needlesteer::control
