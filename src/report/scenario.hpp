#pragma once
#include "core/layers.hpp"
// Which experiment a variant's trials belong to (paper IV.B / IV.D), read from its resolved YAML:
// static/moving tissue (tissue.motion.waveform), straight/curved path (trajectory.shape),
// gel box or liver phantom (tissue.mesh.source, or "liver" in the study name).
#include <string>
#include <string_view>

#include "core/pose.hpp"
#include "mesh/mesh_config.hpp"

namespace needlesteer::report {

enum class ScenarioKind { kStaticStraight, kStaticCurved, kMovingStraight, kMovingCurved, kLiver };

struct ScenarioInfo {
  ScenarioKind kind = ScenarioKind::kStaticStraight;
  MeshConfig mesh;                 // tissue.mesh as resolved: source box | gmsh | liver_phantom, the
                                   // .msh path as written (render rebuilds a phantom or Gmsh mesh)
  std::string skin_volume;         // tissue.skin.volume: the skin as a volume of that mesh
  bool has_box = false;            // the tissue is the generated box below
  Vec3 box_origin = Vec3::Zero();  // smallest corner (m)
  Vec3 box_size = Vec3::Zero();    // edge lengths (m)
  bool dataset = false;            // dataset.record: learning samples from an expert, not an evaluation
  bool guarded = false;            // controller.guard.enabled: a learned controller with its fallback
  // The swept quantities of the mismatch and steerability studies (report/fig_sweeps.hpp).
  double young_modulus = 15e3;                      // Pa: the world's tissue.material.young_modulus
  double friction_coefficient = 0.3;                // the world's insertion.friction_coefficient
  double min_curvature = 0.0, max_curvature = 0.0;  // 1/m: trajectory.*_curvature (arc shape; 0 otherwise)
  double model_young_modulus_scale = 1.0;           // controller.internal_model.young_modulus_scale
  double model_friction_scale = 1.0;                // controller.internal_model.friction_scale
};

/// Human label in the paper's words: "static straight", "static curved", "moving straight", ...
std::string_view scenario_label(ScenarioKind k);
/// Order of the panels: the paper's three gel cases first.
int scenario_order(ScenarioKind k);

/// Classifies one variant. `variant_yaml` is variant.resolved_yaml (a TrialConfig); missing keys
/// take the TrialConfig defaults. `study_name` is the fallback hint ("liver", "curve", "moving").
/// Throws InputError when the YAML does not parse.
ScenarioInfo classify_scenario(std::string_view variant_yaml, std::string_view study_name);

}  // namespace needlesteer::report
