#include "study/cross_checks.hpp"
#include "core/layers.hpp"

#include "core/error.hpp"
#include "io/value_text.hpp"
#include "mesh/box_mesh.hpp"
#include "scene/target_sampler.hpp"

namespace needlesteer::study {

void check_cross_fields(const TrialConfig& c, const std::string& where, const std::string& scope) {
  const auto fail = [&](const std::string& what) { throw InputError(where, scope + ": " + what); };
  const auto m = [](double x) { return format_number(x) + " m"; };

  if (!(c.needle.inner_radius < c.needle.outer_radius))
    fail("needle.inner_radius (" + m(c.needle.inner_radius) + ") must be smaller than needle.outer_radius (" +
         m(c.needle.outer_radius) + ")");
  if (!(c.trajectory.min_curvature <= c.trajectory.max_curvature))
    fail("trajectory.min_curvature (" + format_number(c.trajectory.min_curvature) +
         " 1/m) must not exceed trajectory.max_curvature (" + format_number(c.trajectory.max_curvature) + " 1/m)");
  // The robot holds the base outside the tissue: the needle must reach the end of the path
  // (region targets: checked against the longest path once the scene is built).
  const bool region = region_targets(c.targets);
  if (!region && !(c.needle.length > c.trajectory.length + c.start.tip_offset))
    fail("needle.length (" + m(c.needle.length) + ") must exceed trajectory.length + start.tip_offset (" +
         m(c.trajectory.length + c.start.tip_offset) + ")");
  if (!(c.start.direction.norm() > 0)) fail("start.direction must be a non-zero vector");
  if (c.tissue.motion.waveform != "none" && !(c.tissue.motion.direction.norm() > 0) &&
      !(c.tissue.motion.axis_amplitudes.norm() > 0))
    fail("tissue.motion.direction must be a non-zero vector when tissue.motion.waveform is " +
         c.tissue.motion.waveform);
  if (c.tissue.mesh.source == "gmsh" && c.tissue.mesh.file.empty())
    fail("tissue.mesh.file must name a .msh file when tissue.mesh.source is gmsh");
  if (c.tissue.skin.volume.empty() && c.tissue.skin.clamp != "rim" && c.tissue.skin.clamp != "tissue")
    fail("tissue.skin.clamp ('" + c.tissue.skin.clamp +
         "') must be rim or tissue for the generated skin slab (a face "
         "group name is for a skin from the mesh, tissue.skin.volume)");
  if (!c.tissue.skin.volume.empty() && c.tissue.mesh.source == "box")
    fail(
        "tissue.skin.volume names a volume group of a Gmsh mesh or the liver phantom: it needs tissue.mesh.source "
        "gmsh or liver_phantom (a box tissue: a generated skin slab, tissue.skin.thickness > 0)");
  if (!c.tissue.skin.volume.empty() && c.tissue.skin.thickness > 0)
    fail(
        "tissue.skin.volume and tissue.skin.thickness > 0 exclude each other (a skin from the mesh, or a generated "
        "slab)");
  if (region && c.trajectory.shape != "straight")
    fail("targets.sampling " + c.targets.sampling +
         " needs trajectory.shape straight (the path runs straight from the "
         "entry point to the tumour)");
  if (c.tissue.skin.thickness > 0) {  // the skin slab is generated in front of a box face
    if (c.tissue.mesh.source != "box")
      fail(
          "tissue.skin.thickness > 0 needs tissue.mesh.source box (the skin slab is generated in front of the "
          "box's entry face; with a Gmsh mesh set tissue.skin.thickness to 0)");
    if (box_face_index(c.start.entry_face) < 0)
      fail("tissue.skin.thickness > 0 needs start.entry_face to name a box face (x-, x+, y-, y+, z-, z+), not '" +
           c.start.entry_face + "'");
  }
}

}  // namespace needlesteer::study
