#pragma once
#include "core/layers.hpp"
// The controller's own model of the world (controller.internal_model, control/controller_config.hpp):
// the world's tissue and insertion settings with the model's factors applied. InsertionModel
// builds a second scene and simulation model from them; the world's stay as they are.
#include "control/controller_config.hpp"
#include "fem/material.hpp"
#include "scene/scene_config.hpp"
#include "sim/insertion_config.hpp"

namespace needlesteer::control {

/// One body's material as the controller believes it. InputError (key
/// controller.internal_model.poisson_ratio_scale) when the scaled Poisson ratio leaves (-1, 0.5).
TissueMaterial believed_material(const TissueMaterial& world, const InternalModelConfig& model);
/// The tissue (every body: tissue.material and tissue.skin.material) as the controller believes it.
TissueConfig believed_tissue(const TissueConfig& world, const InternalModelConfig& model);
/// The insertion (friction, puncture and cutting forces) as the controller believes it.
InsertionConfig believed_insertion(const InsertionConfig& world, const InternalModelConfig& model);

/// Whether a controller kind steers with a simulation model (iso-constraint, obj-constraint).
bool is_model_based(const std::string& kind);

}  // namespace needlesteer::control
