#pragma once
#include "core/layers.hpp"
// The needle-tissue insertion model (docs/model.md#coupling): puncture, tip constraint, shaft points,
// axial friction. Owned by the sim layer.
#include <string>

#include "core/config.hpp"

namespace needlesteer::sim {

/// The axial shaft friction law (the order is insertion.friction's names).
enum class ShaftFriction { kNone, kCoulomb, kViscous };

struct InsertionConfig {
  double constraint_spacing = 0.01;  // m between shaft constraint points (paper IV.C: 10 mm)
  double spacing_elements = 1.0;     // shaft points at least this many tissue element sizes apart
  double puncture_force = 0.5;       // N: tip contact force that punctures the surface
  double cutting_force = 0.3;        // N: axial resistance at the tip once inside
  ShaftFriction friction = ShaftFriction::kCoulomb;
  double friction_coefficient = 0.3;     // Coulomb mu
  double viscous_friction = 0.0;         // N s/m^2 (force per unit length per unit sliding speed)
  double shaft_grip = 1.0;               // N/m: Coulomb bound part from the tissue's radial pressure
  double shaft_lateral_stiffness = 0.0;  // N/m: lateral spring at each shaft point (0: rigid)

  void visit_fields(ConfigVisitor& v) {
    v.quantity("constraint_spacing", constraint_spacing, Dimension::kLength, Bounds::positive(),
               {"distance along the path between shaft constraint points", "paper IV.C: 10 mm"});
    v.quantity("spacing_elements", spacing_elements, Dimension::kDimensionless, Bounds::non_negative(),
               {"shaft points are at least this many element sizes of the tet they sit in apart (the size: the edge "
                "of the regular tet of its volume), constraint_spacing where the mesh is finer. Points denser than "
                "the tissue mesh over-constrain it (the multipliers of an embedded constraint must be coarser than "
                "the mesh, the inf-sup condition): their lateral forces alternate in sign, grow, and lock the "
                "Coulomb friction; 0: constraint_spacing alone",
                "chosen: 1 (docs/results/2026-12-22-coulomb-lock.md)"});
    v.quantity("puncture_force", puncture_force, Dimension::kForce, Bounds::non_negative(),
               {"tip contact force at which the needle punctures the tissue surface"});
    v.quantity("cutting_force", cutting_force, Dimension::kForce, Bounds::non_negative(),
               {"axial cutting resistance at the tip after puncture"});
    enum_choice(v, "friction", friction, {"none", "coulomb", "viscous"}, {"axial shaft friction model"});
    v.quantity("friction_coefficient", friction_coefficient, Dimension::kDimensionless, Bounds::non_negative(),
               {"Coulomb friction coefficient mu"});
    v.quantity("viscous_friction", viscous_friction, Dimension::kViscosity, Bounds::non_negative(),
               {"viscous friction: axial force per unit inserted length per unit sliding speed"});
    v.quantity("shaft_grip", shaft_grip, Dimension::kStiffness, Bounds::non_negative(),
               {"coulomb friction: axial force bound per unit inserted length that does not depend on the "
                "lateral force (the tissue's radial pressure on the shaft; without it a straight insertion "
                "has no friction). Each shaft point carries shaft_grip * constraint_spacing",
                "chosen: about 0.1 N at 10 cm, Barnett 2015's friction share (docs/references.md#tissue)"});
    v.quantity("shaft_lateral_stiffness", shaft_lateral_stiffness, Dimension::kStiffness, Bounds::non_negative(),
               {"a spring of this stiffness across the needle between each shaft point's needle point and its "
                "tissue point, for the tissue's local give around the shaft that the mesh does not resolve "
                "(lambda = -k g on the two lateral rows); 0: rigid, the point constraint",
                "1e5 N/m (100 N/mm) in gel_straight, gel_curved, gel_moving and the gel dataset and relabelling "
                "studies; 0 (rigid) in the others. With rigid rows a bent needle can lock: the newest shaft "
                "points' lateral forces alternate in sign and their Coulomb bounds hold the shaft, so the needle "
                "drags the tissue instead of cutting (docs/results/2026-12-21-gel-rigid-rows.md)"});
  }
};

}  // namespace needlesteer::sim
