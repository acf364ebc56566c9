#include "report/scenario.hpp"
#include "core/layers.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "core/error.hpp"
#include "core/units.hpp"
#include "mesh/mesh_config.hpp"
#include "scene/scene_config.hpp"

namespace needlesteer::report {
namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

YAML::Node child(const YAML::Node& n, std::initializer_list<const char*> path) {
  // Node::reset, not operator=: assigning a YAML::Node writes into the node it refers to.
  YAML::Node cur;
  cur.reset(n);
  for (const char* key : path) {
    if (!cur.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node next = cur[key];
    if (!next) return YAML::Node(YAML::NodeType::Undefined);
    cur.reset(next);
  }
  return cur;
}

std::string text_or(const YAML::Node& n, std::string fallback) {
  return n && n.IsScalar() ? n.as<std::string>() : fallback;
}

// A vector of lengths: numbers are SI, strings may carry a unit ("12 cm").
Vec3 vec3_or(const YAML::Node& n, const Vec3& fallback) {
  if (!n || !n.IsSequence() || n.size() != 3) return fallback;
  Vec3 v;
  for (int i = 0; i < 3; ++i) {
    try {
      v[i] = parse_quantity(n[i].as<std::string>(), Dimension::kLength);
    } catch (const std::exception& e) {
      throw InputError("resolved YAML", std::string("bad length in tissue.mesh: ") + e.what());
    }
  }
  return v;
}

}  // namespace

std::string_view scenario_label(ScenarioKind k) {
  switch (k) {
    case ScenarioKind::kStaticStraight: return "static straight";
    case ScenarioKind::kStaticCurved: return "static curved";
    case ScenarioKind::kMovingStraight: return "moving straight";
    case ScenarioKind::kMovingCurved: return "moving curved";
    case ScenarioKind::kLiver: return "liver";
  }
  return "unknown";
}

int scenario_order(ScenarioKind k) { return static_cast<int>(k); }

ScenarioInfo classify_scenario(std::string_view variant_yaml, std::string_view study_name) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(variant_yaml));
  } catch (const YAML::Exception& e) {
    throw InputError("variant.resolved_yaml", std::string("does not parse: ") + e.what());
  }
  const MeshConfig mesh_defaults;
  const std::string name = lower(study_name);
  ScenarioInfo info;
  info.mesh.source = text_or(child(root, {"tissue", "mesh", "source"}), mesh_defaults.source);
  info.mesh.file = text_or(child(root, {"tissue", "mesh", "file"}), "");
  info.mesh.volume = text_or(child(root, {"tissue", "mesh", "volume"}), "");
  info.skin_volume = text_or(child(root, {"tissue", "skin", "volume"}), "");
  const auto length_or = [&](std::initializer_list<const char*> path, double fallback) {
    const YAML::Node n = child(root, path);
    if (!n || !n.IsScalar()) return fallback;
    try {
      return parse_quantity(n.as<std::string>(), Dimension::kLength);
    } catch (const std::exception& e) {
      throw InputError("resolved YAML", std::string("bad length in tissue.mesh: ") + e.what());
    }
  };
  info.mesh.mesh_size = length_or({"tissue", "mesh", "mesh_size"}, mesh_defaults.mesh_size);
  info.mesh.skin_mesh_size = length_or({"tissue", "mesh", "skin_mesh_size"}, mesh_defaults.skin_mesh_size);
  info.mesh.skin_path_mesh_size =
      length_or({"tissue", "mesh", "skin_path_mesh_size"}, mesh_defaults.skin_path_mesh_size);
  info.mesh.skin_path_radius = length_or({"tissue", "mesh", "skin_path_radius"}, mesh_defaults.skin_path_radius);
  try {
    info.mesh.scale = std::stod(text_or(child(root, {"tissue", "mesh", "scale"}), "1"));
  } catch (const std::exception&) {
    throw InputError("resolved YAML", "bad tissue.mesh.scale");
  }
  info.has_box = info.mesh.source == "box";
  info.box_origin = vec3_or(child(root, {"tissue", "mesh", "origin"}), mesh_defaults.origin);
  info.box_size = vec3_or(child(root, {"tissue", "mesh", "size"}), mesh_defaults.size);

  info.dataset = text_or(child(root, {"dataset", "record"}), "false") == "true";
  info.guarded = text_or(child(root, {"controller", "guard", "enabled"}), "false") == "true";
  const auto number_or = [&](std::initializer_list<const char*> path, Dimension dim, double fallback) {
    const YAML::Node n = child(root, path);
    if (!n || !n.IsScalar()) return fallback;
    try {
      return parse_quantity(n.as<std::string>(), dim);
    } catch (const std::exception& e) {
      throw InputError("resolved YAML", std::string("bad number: ") + e.what());
    }
  };
  info.young_modulus = number_or({"tissue", "material", "young_modulus"}, Dimension::kPressure, info.young_modulus);
  info.friction_coefficient =
      number_or({"insertion", "friction_coefficient"}, Dimension::kDimensionless, info.friction_coefficient);
  info.model_young_modulus_scale =
      number_or({"controller", "internal_model", "young_modulus_scale"}, Dimension::kDimensionless, 1.0);
  info.model_friction_scale =
      number_or({"controller", "internal_model", "friction_scale"}, Dimension::kDimensionless, 1.0);
  const std::string waveform = text_or(child(root, {"tissue", "motion", "waveform"}), scene::MotionConfig{}.waveform);
  const std::string shape = text_or(child(root, {"trajectory", "shape"}), scene::TrajectoryConfig{}.shape);
  const bool moving = waveform != "none" ||
                      (!child(root, {"tissue", "motion", "waveform"}) && name.find("moving") != std::string::npos);
  const bool curved =
      shape == "arc" || (!child(root, {"trajectory", "shape"}) &&
                         (name.find("curve") != std::string::npos || name.find("arc") != std::string::npos));
  if (shape == "arc") {
    const scene::TrajectoryConfig defaults;  // header-only: the defaults of scene's config
    info.min_curvature = number_or({"trajectory", "min_curvature"}, Dimension::kDimensionless, defaults.min_curvature);
    info.max_curvature = number_or({"trajectory", "max_curvature"}, Dimension::kDimensionless, defaults.max_curvature);
  }
  if (info.mesh.source == "gmsh" || info.mesh.source == "liver_phantom" || name.find("liver") != std::string::npos)
    info.kind = ScenarioKind::kLiver;
  else if (moving) info.kind = curved ? ScenarioKind::kMovingCurved : ScenarioKind::kMovingStraight;
  else info.kind = curved ? ScenarioKind::kStaticCurved : ScenarioKind::kStaticStraight;
  return info;
}

}  // namespace needlesteer::report
