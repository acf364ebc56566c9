#pragma once
#include "core/layers.hpp"
// Verification of the insertion model over several bodies: the needle pushed straight along the
// centre axis through a skin slab (8 mm, E 20 kPa, nu 0.3, held at its rim), a 5 mm gap and a
// gel (15 kPa), all mirror symmetric about the two planes through the axis. Checks two puncture
// events, no shaft point made in the gap (the 10 mm grid depth falls there), each shaft point in
// the body holding it, the lateral tip deviation, and the insertion force: with the tip in
// either body the cutting force plus each shaft point's Coulomb bound, in the gap (no tip
// constraint) exactly the skin's shaft friction bound, as the needle slides.
// Rows of `needlesteer verify --only insertion`.
#include <limits>
#include <memory>

#include "core/verification.hpp"
#include "sim/insertion_config.hpp"
#include "sim/sim_model.hpp"

namespace needlesteer::sim {

/// What the skin + gap + gel insertion measured.
struct SkinInsertionStats {
  int punctures = 0;  // puncture events
  int gap_steps = 0;  // steps with the tip free between the bodies (not touching the gel)
  double gap_x_lo = std::numeric_limits<double>::infinity(),
         gap_x_hi = -std::numeric_limits<double>::infinity();  // m: tip x then
  double gap_force = 0.0;                                      // N: largest |insertion force| then
  double friction_bound = 0.0;          // N: the skin points' Coulomb bound without lateral force
  int skin_points = 0, gel_points = 0;  // shaft points in each body at the end
  int wrong_body = 0;                   // shaft points whose rest position is not in their tet's body
  int in_gap = 0;                       // shaft points created at a depth the tip spent in the gap
  double lateral = 0.0;                 // m: largest lateral tip deviation
  double min_tissue_force = std::numeric_limits<double>::infinity();  // N: smallest insertion force, tip inside
  double depth = 0.0;                                                 // m at the end
  double gel_spacing = 0.0;  // m: the gel's shaft point spacing (SimModel::shaft_spacing; one tet size)
  // Against the insertion model's forces while sliding (grip = shaft_grip * the point's spacing per
  // shaft point with Coulomb friction, 0 without):
  double gap_ratio_err = 0.0;     // max | |force| / (sum of the points' grips) - 1 | in the gap
  double tissue_force_err = 0.0;  // max |force - (cutting + sum of the points' grips)| / that, tip inside
  int tissue_steps = 0;           // steps that sampled tissue_force_err
};

/// The set-up: gel x in [0, 60] mm clamped at x+, skin x in [-13, -5] mm held at its rim, both
/// 40 x 40 mm centred on the x axis, needle 10 cm; contact on the x- faces.
std::shared_ptr<const SimModel> skin_gap_gel_model(const InsertionConfig& insertion, const SimConfig& sim = {});
/// The insertion (500 steps of 0.1 mm from the tip 1 mm before the skin) with these settings.
SkinInsertionStats run_skin_insertion(const InsertionConfig& insertion, const SimConfig& sim = {});

void add_skin_insertion_rows(VerificationTable& table, const SimConfig& sim = {});

}  // namespace needlesteer::sim
