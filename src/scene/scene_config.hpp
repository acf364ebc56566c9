#pragma once
#include "core/layers.hpp"
// Scenario description: the tissue body (and an optional skin body), boundary conditions and
// motion, where the needle starts, the trajectory and how targets are sampled (docs/model.md#scenarios).
// Owned by the scene layer.
#include <string>

#include "core/config.hpp"
#include "fem/material.hpp"
#include "mesh/mesh_config.hpp"

namespace needlesteer::scene {

/// Prescribed periodic motion of the clamped nodes (the moving gel; respiration on the liver's
/// diaphragm-side surface).
struct MotionConfig {
  std::string waveform = "none";        // none | sine | lujan
  double amplitude = 0.0;               // m (peak-to-peak for lujan, peak for sine)
  double period = 4.0;                  // s
  Vec3 direction{0.0, 0.0, 1.0};        // unit axis of the motion
  Vec3 axis_amplitudes{0.0, 0.0, 0.0};  // m per axis; non-zero: replaces amplitude * direction
  double phase = 0.0;                   // rad: Lujan's phi (sine: added to the argument)
  int lujan_exponent = 2;               // n of cos^{2n}
  double amplitude_scale = 1.0;         // multiplies amplitude * direction or axis_amplitudes
  double max_speed = 0.0;               // m/s; > 0: the amplitude is capped so the peak speed stays at most this

  void visit_fields(ConfigVisitor& v) {
    v.choice("waveform", waveform, {"none", "sine", "lujan"},
             {"motion of the clamped face: none, a sine, or Lujan's cos^2n breathing"});
    v.quantity("amplitude", amplitude, Dimension::kLength, Bounds::non_negative(), {"motion amplitude"});
    v.quantity("period", period, Dimension::kTime, Bounds::positive(),
               {"motion period", "docs/references.md: about 4 s"});
    v.vector3("direction", direction, Dimension::kDimensionless, {"motion direction (normalized)"});
    v.vector3("axis_amplitudes", axis_amplitudes, Dimension::kLength,
              {"amplitude per axis (peak-to-peak for lujan), all in phase; non-zero: used instead of amplitude and "
               "direction. Liver phantom axes: x left-right, y superior-inferior, z anterior-posterior",
               "docs/references.md, liver free breathing: 1.3, 11.9, 3.8 mm"});
    v.quantity("phase", phase, Dimension::kAngle, Bounds::closed(-6.2832, 6.2832),
               {"Lujan's phi: where in the cycle the trial starts (pi/2: mid-cycle); the displacement is taken "
                "relative to t = 0, so the tissue starts at rest in its mesh configuration",
                "chosen: 0 (end of exhale)"});
    v.integer("lujan_exponent", lujan_exponent, Bounds::closed(1, 3),
              {"n of Lujan's cos^2n model", "docs/references.md"});
    v.quantity("amplitude_scale", amplitude_scale, Dimension::kDimensionless, Bounds::non_negative(),
               {"factor on the motion's amplitude (amplitude or axis_amplitudes): drawn, it varies a breathing's "
                "depth and keeps its shape (the direction and the axes' ratios)",
                "chosen: 1; the randomized liver dataset: 0.5-2"});
    v.quantity("max_speed", max_speed, Dimension::kVelocity, Bounds::non_negative(),
               {"cap on the clamp's peak speed: a larger amplitude (or axis_amplitudes) is scaled down to reach it "
                "(sine: peak speed 2 pi a / T); 0: no cap. With a drawn amplitude and period it keeps every trial's "
                "motion one the robot can follow",
                "chosen: 0; the randomized gel dataset: 80% of robot.max_linear_speed"});
  }
};

/// An optional skin layer (paper IV.D): a second body, a box slab in front of the tissue box's
/// entry face (start.entry_face), separated from it by a gap, with the box's lateral extent and
/// cells, its own material, clamped around its rim (or on the tissue's clamp face tag) and moving
/// with the tissue's clamp.
/// Or (skin.volume) the skin is a volume group of the tissue's own Gmsh mesh or phantom, held on
/// the face group skin.clamp. Its held nodes move by motion_gain (per axis) times tissue.motion.
struct SkinConfig {
  double thickness = 0.0;           // m; 0: no skin
  double gap = 5e-3;                // m between the skin's inner face and the tissue's entry face
  int cells = 2;                    // cells through the thickness
  std::string volume;               // 3D physical group of the tissue mesh that is the skin ("": none)
  std::string clamp = "rim";        // box skin: rim | tissue; mesh skin: a face group
  Vec3 motion_gain{1.0, 1.0, 1.0};  // per axis, times the tissue's clamp motion
  TissueMaterial material{20e3, 0.3};

  void visit_fields(ConfigVisitor& v) {
    v.quantity("thickness", thickness, Dimension::kLength, Bounds::non_negative(),
               {"skin slab thickness; 0: no skin (one tissue body). Needs tissue.mesh.source box and start.entry_face "
                "naming a box face",
                "chosen: 0, every study without a skin is unchanged"});
    v.quantity("gap", gap, Dimension::kLength, Bounds::positive(),
               {"free space between the skin and the tissue's entry face: the needle crosses it unconstrained "
                "(> 0: the bodies are separate, not tied; they do not collide with each other)",
                "chosen: 5 mm"});
    v.integer("cells", cells, Bounds::at_least(1),
              {"skin cells through the thickness (6 tetrahedra each; lateral cells: the tissue box's)", "chosen: 2"});
    v.text("volume", volume,
           {"the skin as a 3D physical group of the tissue's Gmsh mesh or liver phantom (thickness must be 0); "
            "empty: the generated box slab (thickness > 0) or no skin",
            "liver studies: skin"});
    v.text("clamp", clamp,
           {"skin Dirichlet nodes, moving with tissue.motion times motion_gain. Box slab: rim (its four faces around "
            "the entry axis, skin held at its edges) or tissue (its face with the tissue.clamp tag); mesh skin "
            "(volume): the name of its held face group",
            "chosen: rim (a slab held on one face only bends through the gap into the tissue before the tip "
            "punctures it: docs/results/2026-12-15-controller-choices.md); liver phantom: skin_rim"});
    v.vector3("motion_gain", motion_gain, Dimension::kDimensionless,
              {"the skin's held nodes move by these factors (per axis) times the tissue's clamp motion",
               "chosen: 1, 1, 1 (the gel: skin and gel move together); liver studies: 1, 1, 0.5 (the abdominal "
               "wall moves with the liver, anterior-posterior at half its amplitude)"});
    v.section("material", {"skin material"}, [this](ConfigVisitor& inner) {
      material.visit_fields(inner, {"paper IV.D: skin 20 kPa", "paper IV.D: skin 0.3"});
    });
  }
};

struct TissueConfig {
  MeshConfig mesh;
  TissueMaterial material;
  std::string clamp = "y-";  // tagged boundary face held by Dirichlet conditions, moving
  std::string held;          // tagged boundary face held still ("": none)
  MotionConfig motion;
  SkinConfig skin;

  void visit_fields(ConfigVisitor& v) {
    visit_section(v, "mesh", mesh, {"tissue mesh"});
    visit_section(v, "material", material, {"tissue material"});
    v.text("clamp", clamp,
           {"clamped boundary face, moved by tissue.motion: box faces are x-, x+, y-, y+, z-, z+; Gmsh "
            "meshes use their physical group names (the liver: diaphragm, driven by respiration)"});
    v.text("held", held,
           {"a boundary face group held still at its rest position (ligaments); empty: none. A node "
            "on both clamp and held moves with the clamp",
            "chosen: none"});
    visit_section(v, "motion", motion, {"prescribed motion of the clamped face"});
    visit_section(v, "skin", skin,
                  {"optional skin layer in front of the entry face: a second body with its own material"});
  }
};

struct NeedleStartConfig {
  std::string entry_face = "x-";       // the entry point is this face's centre ("": use entry_point)
  Vec3 entry_point{0.0, 0.0, 0.0};     // m, on the tissue surface
  Vec3 direction{1.0, 0.0, 0.0};       // initial needle axis (base -> tip), used by `normal`
  std::string orientation = "normal";  // normal | trajectory (aligned with the trajectory)
  double tip_offset = 0.0;             // m: tip starts this far before the entry point

  void visit_fields(ConfigVisitor& v) {
    v.text("entry_face", entry_face,
           {"tagged boundary face whose centre (area-weighted) is the entry point; empty: use entry_point",
            "paper IV.B: the face opposite the clamp or a side face"});
    v.vector3("entry_point", entry_point, Dimension::kLength,
              {"entry point on the tissue surface (used when entry_face is empty)"});
    v.vector3("direction", direction, Dimension::kDimensionless,
              {"needle axis (base to tip) when orientation is normal"});
    v.choice("orientation", orientation, {"normal", "trajectory"},
             {"start pose: normal to the entry face (bending needed) or aligned with the trajectory", "paper III.A.1"});
    v.quantity("tip_offset", tip_offset, Dimension::kLength, Bounds::non_negative(),
               {"the tip starts this far before the entry point, outside the tissue"});
  }
};

struct TrajectoryConfig {
  std::string shape = "straight";  // straight | arc
  double length = 0.10;            // m along the path (paper IV.B: 10 cm)
  double target_speed = 2e-3;      // m/s: the virtual target slides along the path
  double min_curvature = 2.0;      // 1/m (arc radius 0.5 m)
  double max_curvature = 5.0;      // 1/m (arc radius 0.2 m)

  void visit_fields(ConfigVisitor& v) {
    v.choice("shape", shape, {"straight", "arc"}, {"trajectory from the entry point to the target"});
    v.quantity("length", length, Dimension::kLength, Bounds::positive(),
               {"path length from the entry point to the target", "paper IV.B: 10 cm"});
    v.quantity("target_speed", target_speed, Dimension::kVelocity, Bounds::positive(),
               {"speed of the virtual target along the path", "paper IV.B: 2 mm/s"});
    v.quantity("min_curvature", min_curvature, Dimension::kDimensionless, Bounds::non_negative(),
               {"smallest arc curvature sampled (1/m)"});
    v.quantity("max_curvature", max_curvature, Dimension::kDimensionless, Bounds::non_negative(),
               {"largest arc curvature sampled (1/m)"});
  }
};

struct TargetConfig {
  std::string sampling = "random";  // random | grid | region | region_grid
  int grid_u = 25;                  // grid: directions across the first axis normal to the entry direction
  int grid_v = 20;                  //       and across the second
  double max_angle = 0.35;          // rad: half-angle of the cone around the entry direction
  double boundary_margin = 5e-3;    // m: targets keep at least this far from the mesh boundary
  Vec3 centre{0.0, 0.0, 0.0};       // m: region sampling: centre of the ball of targets (tumours)
  double radius = 0.015;            // m: region sampling: its radius
  int max_attempts = 1000;          // rejection-sampling draws before giving up

  void visit_fields(ConfigVisitor& v) {
    v.choice(
        "sampling", sampling, {"random", "grid", "region", "region_grid"},
        {"random: each trial draws its target (uniform on the cone's cap; evaluation studies); grid: trial i "
         "takes cell c = (i s) mod n of a grid_u x grid_v = n grid of directions, s ~ n / golden ratio coprime with n, "
         "so that any first trials spread over the grid (straight trajectories; dataset studies, paper III.A.1: "
         "targets equally distributed in the far part of the gel); region: a tumour drawn uniformly in the ball "
         "(centre, radius), the path the straight line from the entry point to it, trajectory.length unused "
         "(the liver, paper IV.D); region_grid: the cell centres of a grid_u^3 lattice over the ball's cube that "
         "lie in the ball, trial i taking point (i s) mod m as grid does (the liver dataset's pseudo-tumours, "
         "paper III.A.2)"});
    v.integer("grid_u", grid_u, Bounds::at_least(1),
              {"grid: number of directions across the angle range [-max_angle, max_angle] about the first axis "
               "normal to the entry direction",
               "chosen: 25 x 20 = 500 targets (paper III.A.1)"});
    v.integer("grid_v", grid_v, Bounds::at_least(1),
              {"grid: number of directions across [-max_angle, max_angle] about the second axis (cell c: u = c mod "
               "grid_u, v = c / grid_u; study.trials <= grid_u x grid_v)",
               "chosen: 20"});
    v.quantity("max_angle", max_angle, Dimension::kAngle, Bounds::closed(0.0, 1.2),
               {"targets (the chord entry -> target for arcs) lie within this angle of the entry direction",
                "paper Fig. 4: far part of the gel"});
    v.quantity("boundary_margin", boundary_margin, Dimension::kLength, Bounds::non_negative(),
               {"smallest distance from a target to the tissue boundary", "chosen: 5 mm"});
    v.vector3("centre", centre, Dimension::kLength,
              {"region sampling: centre of the ball the tumours lie in (rest frame)",
               "liver studies: (-30, -5, 0) mm, 25 mm inside the phantom's right lobe"});
    v.quantity("radius", radius, Dimension::kLength, Bounds::positive(),
               {"region sampling: radius of that ball", "chosen: 15 mm"});
    v.integer("max_attempts", max_attempts, Bounds::at_least(1),
              {"rejection-sampling draws per trial before the settings are reported as impossible"});
  }
};

}  // namespace needlesteer::scene
