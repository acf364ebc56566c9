#include "sim/sim_model.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace needlesteer::sim {

std::shared_ptr<const SimModel> SimModel::create(std::shared_ptr<const TissueModel> tissue,
                                                 std::shared_ptr<const BeamModel> needle, const SimConfig& sim,
                                                 const InsertionConfig& insertion,
                                                 const std::vector<std::string>& entry_faces) {
  NS_CHECK(!entry_faces.empty(), "SimModel: at least one entry face");
  NS_CHECK(tissue && needle, "SimModel: tissue and needle models are required");
  std::shared_ptr<SimModel> m(new SimModel());
  m->tissue_ = std::move(tissue);
  m->needle_ = std::move(needle);
  m->sim_ = sim;
  m->insertion_ = insertion;
  const TetMesh& mesh = m->tissue_->mesh();
  const std::string& entry_face = entry_faces.front();
  std::vector<int> tags{mesh.tag_id(entry_face)};  // InputError naming the known tags
  for (std::size_t k = 1; k < entry_faces.size(); ++k) {
    const auto it = std::find(mesh.tag_names.begin(), mesh.tag_names.end(), entry_faces[k]);
    if (it != mesh.tag_names.end()) tags.push_back(static_cast<int>(it - mesh.tag_names.begin()));
  }
  m->entry_triangles_.resize(static_cast<std::size_t>(m->tissue_->num_bodies()));
  bool any = false;
  for (const auto& f : mesh.faces)
    if (std::find(tags.begin(), tags.end(), f.tag) != tags.end()) {
      m->entry_triangles_[static_cast<std::size_t>(m->tissue_->body_of_node(f.nodes[0]))].push_back(f.nodes);
      any = any || f.tag == tags.front();
    }
  if (!any) throw InputError("entry face", "face tag '" + entry_face + "' has no triangles");
  m->element_size_.resize(static_cast<std::size_t>(mesh.num_tets()));
  for (int e = 0; e < mesh.num_tets(); ++e)
    m->element_size_[static_cast<std::size_t>(e)] = std::cbrt(6.0 * std::sqrt(2.0) * std::abs(mesh.tet_volume(e)));
  m->locator_ = std::make_unique<TetLocator>(mesh);  // references the model's mesh (kept alive by tissue_)
  return m;
}

}  // namespace needlesteer::sim
