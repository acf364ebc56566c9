#include "control/internal_model.hpp"
#include "core/layers.hpp"

#include <string>

#include "core/error.hpp"

namespace needlesteer::control {

TissueMaterial believed_material(const TissueMaterial& world, const InternalModelConfig& model) {
  TissueMaterial m = world;
  m.young_modulus *= model.young_modulus_scale;
  m.poisson_ratio *= model.poisson_ratio_scale;
  m.density *= model.density_scale;
  if (!(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5))
    throw InputError("controller.internal_model.poisson_ratio_scale",
                     "the controller's Poisson ratio " + std::to_string(world.poisson_ratio) + " x " +
                         std::to_string(model.poisson_ratio_scale) + " = " + std::to_string(m.poisson_ratio) +
                         " must be in (-1, 0.5)");
  return m;
}

TissueConfig believed_tissue(const TissueConfig& world, const InternalModelConfig& model) {
  TissueConfig t = world;
  t.material = believed_material(world.material, model);
  t.skin.material = believed_material(world.skin.material, model);
  return t;
}

InsertionConfig believed_insertion(const InsertionConfig& world, const InternalModelConfig& model) {
  InsertionConfig c = world;
  c.friction_coefficient *= model.friction_scale;
  c.viscous_friction *= model.friction_scale;
  c.shaft_grip *= model.friction_scale;
  c.puncture_force *= model.puncture_force_scale;
  c.cutting_force *= model.cutting_force_scale;
  return c;
}

bool is_model_based(const std::string& kind) { return kind == "iso-constraint" || kind == "obj-constraint"; }

}  // namespace needlesteer::control
