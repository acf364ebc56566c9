#pragma once
#include "core/layers.hpp"
// The immutable model of a needle insertion (docs/design.md#model-and-state): the tissue (one or several bodies,
// fem/tissue_model.hpp), the needle, the solver and insertion settings, and the derived lookup
// data (rest-mesh point locator over every body, each body's entry surface). Built once per
// variant, shared read-only by every trial and thread.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "fem/beam_model.hpp"
#include "fem/tissue_model.hpp"
#include "mesh/tet_locator.hpp"
#include "sim/insertion_config.hpp"
#include "sim/sim_config.hpp"

namespace needlesteer::sim {

class SimModel {
 public:
  /// `entry_faces`: tags of the tissue boundary faces the needle tip may touch and puncture
  /// ("x-" for the default gel; the skin's outer face and the liver's surface groups), in every
  /// body that has them. InputError when the first tag is unknown or has no triangles (the
  /// others may be absent).
  static std::shared_ptr<const SimModel> create(std::shared_ptr<const TissueModel> tissue,
                                                std::shared_ptr<const BeamModel> needle, const SimConfig& sim,
                                                const InsertionConfig& insertion,
                                                const std::vector<std::string>& entry_faces);
  static std::shared_ptr<const SimModel> create(std::shared_ptr<const TissueModel> tissue,
                                                std::shared_ptr<const BeamModel> needle, const SimConfig& sim,
                                                const InsertionConfig& insertion, const std::string& entry_face) {
    return create(std::move(tissue), std::move(needle), sim, insertion, std::vector<std::string>{entry_face});
  }

  const TissueModel& tissue() const { return *tissue_; }
  const std::shared_ptr<const TissueModel>& tissue_ptr() const { return tissue_; }
  const BeamModel& needle() const { return *needle_; }
  const SimConfig& sim() const { return sim_; }
  const InsertionConfig& insertion() const { return insertion_; }
  /// Point location on the rest mesh of all bodies (material points of the constraints).
  const TetLocator& rest_locator() const { return *locator_; }
  /// The size of tet e (m): the edge of the regular tet of its rest volume.
  double element_size(int tet) const { return element_size_[static_cast<std::size_t>(tet)]; }
  /// Depth (m) between a shaft point in tet e and the next one: constraint_spacing, or
  /// spacing_elements element sizes where the mesh is coarser (docs/model.md#coupling).
  double shaft_spacing(int tet) const {
    return std::max(insertion_.constraint_spacing, insertion_.spacing_elements * element_size(tet));
  }
  /// Boundary triangles of body b's entry face (outward normals; empty when it has none).
  const std::vector<Tri>& entry_triangles(int body = 0) const { return entry_triangles_[body]; }

 private:
  SimModel() = default;
  std::shared_ptr<const TissueModel> tissue_;
  std::shared_ptr<const BeamModel> needle_;
  SimConfig sim_;
  InsertionConfig insertion_;
  std::unique_ptr<TetLocator> locator_;
  std::vector<std::vector<Tri>> entry_triangles_;  // per body
  std::vector<double> element_size_;               // per tet (m)
};

}  // namespace needlesteer::sim
