# A steerability map (issue 13 part 3): how tight a curve a stiff needle steered only at its base
# can follow, and how that depends on the tissue. End error against the trajectory's curvature
# (0.2 to 5 1/m: arc radius 5 m to 20 cm) and the tissue's stiffness (5, 15, 50 kPa) for
# obj-constraint, iso-constraint and the fcn (trained on the 15 kPa gel: on 5 and 50 kPa its
# model is also not the world). Each variant draws arcs of one curvature (min = max) in a plane
# drawn per trial, 10 cm along the arc, from the same entry as gel_curved.yaml (its base).
#
#   needlesteer study studies/steerability_gel.yaml      # 45 variants x 20 trials -> results/steerability_gel.sqlite
#   needlesteer figures results/steerability_gel.sqlite --only steerability   # -> steerability.png + .csv
#
# The shaft points are every 10 mm (spacing_elements 0) with rigid lateral rows, as when this
# study's results were made (docs/results/2026-12-18-steerability-gel.md), so the fcn variants use the model
# trained that way, models/gel_fcn_rigid.nsmodel. That coupling can lock the Coulomb friction
# (docs/results/2026-12-22-coulomb-lock.md): these are the older physics, not gel_straight's.

base: gel_curved.yaml

study:
  description: "Steerability map: gel arcs of curvature 0.2-5 1/m in 5-50 kPa tissue, iso / obj / fcn (issue 13)"
  trials: 20                      # per cell: 45 variants

trajectory:
  max_curvature: 0.2              # 1/m: each variant sets min and max to its one curvature

insertion:
  spacing_elements: 0             # the coupling these results were made with (see the top)

variants:                         # identical trials (arc planes, seeds) for every variant
  - sweep:
      name: "{c}-k{k}-E{E}"       # controller-k<curvature, 1/m>-E<kPa>
      over:
        c:
          obj: {controller: {kind: obj-constraint}}
          iso: {controller: {kind: iso-constraint}}
          fcn: {controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}}
        E: {"5": 5 kPa, "15": 15 kPa, "50": 50 kPa}
        k: [0.2, 0.5, 1, 2, 5]
      set:
        tissue.material.young_modulus: E
        trajectory.min_curvature: k
        trajectory.max_curvature: k
