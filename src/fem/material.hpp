#pragma once
#include "core/layers.hpp"
// Tissue material: isotropic linear elasticity (co-rotational), lumped mass, Rayleigh damping.
#include <string_view>

#include "core/config.hpp"

namespace needlesteer::fem {

struct TissueMaterial {
  double young_modulus = 15e3;      // Pa
  double poisson_ratio = 0.45;      // -
  double density = 1000.0;          // kg/m^3
  double rayleigh_mass = 0.1;       // alpha (1/s): damping = alpha M + beta K
  double rayleigh_stiffness = 0.1;  // beta (s)

  /// Where the defaults of E and nu come from (they differ between the tissue and the skin).
  struct Sources {
    std::string_view young_modulus, poisson_ratio;
  };

  void visit_fields(ConfigVisitor& v) {
    visit_fields(v, {"chosen: soft gelatin phantom (10-50 kPa); liver 8 kPa, skin 20 kPa (paper IV.D)",
                     "SOFA needle demo: 0.45"});
  }
  void visit_fields(ConfigVisitor& v, const Sources& sources) {
    v.quantity("young_modulus", young_modulus, Dimension::kPressure, Bounds::positive(),
               {"Young's modulus E", sources.young_modulus});
    v.quantity("poisson_ratio", poisson_ratio, Dimension::kDimensionless, Bounds::open(-1.0, 0.5),
               {"Poisson ratio nu, in (-1, 0.5)", sources.poisson_ratio});
    v.quantity("density", density, Dimension::kDensity, Bounds::positive(), {"mass density", "water-like tissue"});
    v.quantity("rayleigh_mass", rayleigh_mass, Dimension::kFrequency, Bounds::non_negative(),
               {"Rayleigh mass damping alpha (1/s)", "SOFA default 0.1"});
    v.quantity("rayleigh_stiffness", rayleigh_stiffness, Dimension::kTime, Bounds::non_negative(),
               {"Rayleigh stiffness damping beta (s)", "SOFA default 0.1"});
  }
};

}  // namespace needlesteer::fem
