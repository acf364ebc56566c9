#pragma once
#include "core/layers.hpp"
// The needle: a co-rotational 3D beam, 6 DOF per node, clamped at its base to the EEF pose.
#include <string>

#include "core/config.hpp"

namespace needlesteer::fem {

struct NeedleConfig {
  double length = 0.15;                  // m
  int nodes = 13;                        // beam nodes (elements = nodes - 1)
  double young_modulus = 200e9;          // Pa
  double poisson_ratio = 0.3;            // -
  double outer_radius = 0.723e-3;        // m
  double inner_radius = 0.0;             // m (0: solid; > 0: hollow)
  double density = 7850.0;               // kg/m^3 (steel)
  std::string beam = "euler-bernoulli";  // euler-bernoulli | timoshenko
  std::string mass = "lumped";           // lumped | consistent
  double rayleigh_mass = 0.0;            // alpha (1/s): damping = alpha M + beta K
  double rayleigh_stiffness = 0.0;       // beta (s)

  void visit_fields(ConfigVisitor& v) {
    v.quantity("length", length, Dimension::kLength, Bounds::positive(),
               {"needle length from the base (EEF) to the tip", "chosen: 15 cm, longer than the 10 cm insertion"});
    v.integer("nodes", nodes, Bounds::at_least(2), {"beam nodes", "paper IV.B: 13"});
    v.quantity("young_modulus", young_modulus, Dimension::kPressure, Bounds::positive(),
               {"Young's modulus", "paper IV.B: 200 GPa"});
    v.quantity("poisson_ratio", poisson_ratio, Dimension::kDimensionless, Bounds::open(-1.0, 0.5),
               {"Poisson ratio", "paper IV.B: 0.3"});
    v.quantity("outer_radius", outer_radius, Dimension::kLength, Bounds::positive(),
               {"outer radius", "paper IV.B: 0.723 mm"});
    v.quantity("inner_radius", inner_radius, Dimension::kLength, Bounds::non_negative(),
               {"inner radius of a hollow needle (0: solid); must be below outer_radius"});
    v.quantity("density", density, Dimension::kDensity, Bounds::positive(), {"mass density", "stainless steel"});
    v.choice("beam", beam, {"euler-bernoulli", "timoshenko"}, {"beam theory of the elements"});
    v.choice("mass", mass, {"lumped", "consistent"},
             {"needle mass matrix: lumped (diagonal, with rotational inertia) or consistent"});
    v.quantity("rayleigh_mass", rayleigh_mass, Dimension::kFrequency, Bounds::non_negative(),
               {"needle Rayleigh mass damping alpha (1/s)", "chosen: 0, the tissue damps the needle"});
    v.quantity("rayleigh_stiffness", rayleigh_stiffness, Dimension::kTime, Bounds::non_negative(),
               {"needle Rayleigh stiffness damping beta (s)", "chosen: 0, the tissue damps the needle"});
  }
};

}  // namespace needlesteer::fem
