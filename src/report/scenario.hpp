#pragma once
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
  MeshConfig mesh;                  // tissue.mesh as resolved: source box | gmsh | liver_phantom, the
                                    // .msh path as written (render rebuilds a phantom or Gmsh mesh)
  std::string skin_volume;          // tissue.skin.volume: the skin as a volume of that mesh
  bool has_box = false;             // the tissue is the generated box below
  Vec3 box_origin = Vec3::Zero();   // smallest corner (m)
  Vec3 box_size = Vec3::Zero();     // edge lengths (m)
  bool dataset = false;             // dataset.record: learning samples from an expert, not an evaluation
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
