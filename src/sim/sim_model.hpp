#pragma once
// The immutable model of a needle insertion (DESIGN.md 3, 5): one tissue body, the needle, the
// solver and insertion settings, and the derived lookup data (rest-mesh point locator, the entry
// surface). Built once per variant, shared read-only by every trial and thread.
#include <memory>
#include <string>
#include <vector>

#include "fem/beam_model.hpp"
#include "fem/tissue_model.hpp"
#include "mesh/tet_locator.hpp"
#include "sim/insertion_config.hpp"
#include "sim/sim_config.hpp"

namespace needlesteer {

class SimModel {
 public:
  /// `entry_face`: tag of the tissue boundary faces the needle tip may touch and puncture
  /// ("x-" for the default gel). InputError when the tag is unknown.
  static std::shared_ptr<const SimModel> create(std::shared_ptr<const TissueModel> tissue,
                                                std::shared_ptr<const BeamModel> needle,
                                                const SimConfig& sim, const InsertionConfig& insertion,
                                                const std::string& entry_face);

  const TissueModel& tissue() const { return *tissue_; }
  const std::shared_ptr<const TissueModel>& tissue_ptr() const { return tissue_; }
  const BeamModel& needle() const { return *needle_; }
  const SimConfig& sim() const { return sim_; }
  const InsertionConfig& insertion() const { return insertion_; }
  /// Point location on the rest mesh (material points of the constraints).
  const TetLocator& rest_locator() const { return *locator_; }
  /// Boundary triangles of the entry face (outward normals).
  const std::vector<Tri>& entry_triangles() const { return entry_triangles_; }

 private:
  SimModel() = default;
  std::shared_ptr<const TissueModel> tissue_;
  std::shared_ptr<const BeamModel> needle_;
  SimConfig sim_;
  InsertionConfig insertion_;
  std::unique_ptr<TetLocator> locator_;
  std::vector<Tri> entry_triangles_;
};

}  // namespace needlesteer
