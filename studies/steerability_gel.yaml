# A steerability map (issue 13 part 3): how tight a curve a stiff needle steered only at its base
# can follow, and how that depends on the tissue. End error against the trajectory's curvature
# (0.2 to 5 1/m: arc radius 5 m to 20 cm) and the tissue's stiffness (5, 15, 50 kPa) for
# obj-constraint, iso-constraint and the fcn with and without its guard (trained on drawn gels,
# straight paths only: the arcs are its extrapolation). Each variant draws arcs of one curvature (min = max) in a plane
# drawn per trial, 10 cm along the arc, from the same entry as gel_curved.yaml (its base).
#
#   needlesteer study studies/steerability_gel.yaml      # 60 variants x 20 trials -> results/steerability_gel.sqlite
#   needlesteer figures results/steerability_gel.sqlite --only steerability   # -> steerability.png + .csv
#
# The coupling is gel_curved's (Coulomb friction on points one element apart, rigid lateral
# rows) and the fcn is its shipped model, trained on drawn gels (E 5-50 kPa) on straight paths
# only; fcn-guarded adds its out-of-distribution guard (controller.guard, obj-constraint fallback).

base: gel_curved.yaml

study:
  description: "Steerability map: gel arcs of curvature 0.2-5 1/m in 5-50 kPa tissue, iso / obj / fcn (issue 13)"
  trials: 20                      # per cell: 60 variants

trajectory:
  max_curvature: 0.2              # 1/m: each variant sets min and max to its one curvature

variants:                         # identical trials (arc planes, seeds) for every variant
  - sweep:
      name: "{c}-k{k}-E{E}"       # controller-k<curvature, 1/m>-E<kPa>
      over:
        c:
          obj: {controller: {kind: obj-constraint}}
          iso: {controller: {kind: iso-constraint}}
          fcn: {controller: {kind: fcn, model: ../models/gel_fcn.nsmodel}}
          fcn-guarded: {controller: {kind: fcn, model: ../models/gel_fcn.nsmodel, guard: {enabled: true}}}
        E: {"5": 5 kPa, "15": 15 kPa, "50": 50 kPa}
        k: [0.2, 0.5, 1, 2, 5]
      set:
        tissue.material.young_modulus: E
        trajectory.min_curvature: k
        trajectory.max_curvature: k
