#pragma once
#include "core/layers.hpp"
// The liver phantom (paper IV.D; the CT-derived 3D-IRCADb-02 mesh is not available offline), made
// with the Gmsh API (OpenCASCADE kernel) on any machine. Frame: x left-right (+ to the patient's
// left), y superior-inferior (+ towards the head), z anterior-posterior (+ to the front), metres.
//   liver: a large right lobe (ellipsoid centre (-30, 0, 0) mm, semi-axes 80 x 75 x 50 mm) fused
//          with a thinner left lobe (centre (50, 20, 12) mm, semi-axes 65 x 45 x 25 mm): about
//          22 x 15 x 10 cm. Its parts above y = 35 mm (the dome) and behind z = -25 mm (the
//          posterior bare area, attached to the diaphragm) are cut off as further volumes of the
//          same body (conformal), so that their outer surface is the diaphragm-side surface: the
//          liver hangs from it and rests on it, and respiration drives it there.
//   skin:  the abdominal wall in front of the right lobe, a slab x in [-90, 30] mm, y in
//          [-60, 60] mm, z in [60, 75] mm: 15 mm thick, 10 mm in front of the liver's anterior
//          point (-30, 0, 50) mm; the needle enters at its outer face's centre (-30, 0, 75) mm.
// Physical groups (the names a user mesh provides too, schema/study.md):
//   volumes  liver, skin
//   surfaces diaphragm (the liver's superior dome and posterior bare area, driven by respiration),
//            liver_surface (the rest
//            of the liver's surface), skin_outer (z = 75 mm, the entry face), skin_inner, skin_rim
//            (the wall's four edges, held).
#include "mesh/mesh_config.hpp"

namespace needlesteer::mesh {

/// Builds and meshes the phantom as the current Gmsh model; call inside a GmshSession
/// (mesh/gmsh_import.hpp). `config.mesh_size` (liver) and `config.skin_mesh_size` (wall) set the
/// element sizes. InputError if a size is not positive or Gmsh fails.
void make_liver_phantom_model(const MeshConfig& config);

}  // namespace needlesteer::mesh
