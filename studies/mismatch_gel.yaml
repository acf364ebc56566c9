# Controller model != world (issue 13 part 2): the straight gel insertion of gel_straight.yaml
# (its base) where the controller's model of the tissue is not the tissue. In the paper the
# inverse simulation (the controller's model) and the direct one (the world) are different
# programs; a surgeon's model never matches the patient.
#
# Every controller believes the base gel (15 kPa, Coulomb mu 0.3, shaft grip 1 N/m) and meets a
# world that is not it: for a ratio r = controller's value / world's value, the world's Young's
# modulus is 15 kPa / r for r = 0.5, 0.75, 1, 1.5, 2, its friction the base's / r for r = 0.5, 2.
# iso- and obj-constraint hold the base as their controller.internal_model (the world's values
# times r; state synchronized from the world at every step); the fcn's model is its training
# data (studies/dataset_gel.yaml, drawn around the base gel), so it sits at the world's ratio.
# The sweeps below set the belief (r) and the
# world (base / r) from one number, so the two agree by construction. The *-matched variants
# run iso and obj in the six other worlds with a model that is that world: the figure draws them
# beside the mismatched boxes ("model = world").
#
#   needlesteer study studies/mismatch_gel.yaml          # 40 variants x 20 trials -> results/mismatch_gel.sqlite
#   needlesteer figures results/mismatch_gel.sqlite --only mismatch   # -> mismatch.png + .csv
#
# The coupling is gel_straight's (Coulomb friction on points one element apart, rigid lateral
# rows) and the fcn is its shipped model, trained on drawn gels (E 5-50 kPa, mu 0.1-0.5), so
# E ratios 0.5-2 and mu 0.15 lie inside what it saw and mu 0.6 just outside. fcn-guarded is the
# fcn with its out-of-distribution guard (controller.guard), obj-constraint as the fallback.

base: gel_straight.yaml

study:
  description: "Straight gel insertions where the controller's model is not the world: E and friction ratios 0.5-2 (issue 13)"
  trials: 20                      # per variant: 40 variants

variants:                         # identical trials (targets, seeds) for every variant; name: controller-<E or mu><ratio>
  - sweep:
      name: "obj-E{r}"
      variant: {controller: {kind: obj-constraint}}
      over: {r: [0.5, 0.75, 1, 1.5, 2]}
      set: &believe-E             # the controller believes the base gel; the world's E is base / r
        controller.internal_model.young_modulus_scale: r
        tissue.material.young_modulus: base / r
  - sweep:
      name: "obj-mu{r}"
      variant: {controller: {kind: obj-constraint}}
      over: {r: [0.5, 2]}
      set: &believe-mu            # friction_scale scales friction_coefficient and shaft_grip
        controller.internal_model.friction_scale: r
        insertion.friction_coefficient: base / r
        insertion.shaft_grip: base / r
  - sweep: {name: "iso-E{r}", variant: {controller: {kind: iso-constraint}}, over: {r: [0.5, 0.75, 1, 1.5, 2]}, set: *believe-E}
  - sweep: {name: "iso-mu{r}", variant: {controller: {kind: iso-constraint}}, over: {r: [0.5, 2]}, set: *believe-mu}

  # matched references: the same worlds with a model that is the world (ratio 1), so the figure
  # separates what the mismatch costs from what the stiffer or softer world costs
  - sweep:
      name: "obj-E{r}-matched"
      variant: {controller: {kind: obj-constraint}}
      over: {r: [0.5, 0.75, 1.5, 2]}
      set: &world-E {tissue.material.young_modulus: base / r}
  - sweep:
      name: "obj-mu{r}-matched"
      variant: {controller: {kind: obj-constraint}}
      over: {r: [0.5, 2]}
      set: &world-mu {insertion.friction_coefficient: base / r, insertion.shaft_grip: base / r}
  - sweep: {name: "iso-E{r}-matched", variant: {controller: {kind: iso-constraint}}, over: {r: [0.5, 0.75, 1.5, 2]}, set: *world-E}
  - sweep: {name: "iso-mu{r}-matched", variant: {controller: {kind: iso-constraint}}, over: {r: [0.5, 2]}, set: *world-mu}

  # the fcn's model is its training data (the base gel's neighbourhood): its worlds are the
  # mismatched ones
  - sweep:
      name: "fcn-E{r}"
      variant: &fcn {controller: {kind: fcn, model: ../models/gel_fcn.nsmodel}}
      over: {r: [0.5, 0.75, 1, 1.5, 2]}
      set: *world-E
  - sweep: {name: "fcn-mu{r}", variant: *fcn, over: {r: [0.5, 2]}, set: *world-mu}
  - sweep:
      name: "fcn-guarded-E{r}"
      variant: &fcn-guarded {controller: {kind: fcn, model: ../models/gel_fcn.nsmodel, guard: {enabled: true}}}
      over: {r: [0.5, 0.75, 1, 1.5, 2]}
      set: *world-E
  - sweep: {name: "fcn-guarded-mu{r}", variant: *fcn-guarded, over: {r: [0.5, 2]}, set: *world-mu}
