# Gel behind a skin layer (paper IV.D's two bodies on the gel phantom): the needle punctures a
# 10 mm skin (E 20 kPa, nu 0.3, held at its rim), crosses a 5 mm gap unconstrained, then contacts
# and punctures the gel. Open loop vs iso-constraint and the learned fcn (trained without a skin:
# 0.019 mm over 10 trials against iso-constraint's 0.015, its guard never handing over) on the same
# few trials; everything else is gel_straight.yaml's.
#
#   needlesteer study studies/gel_skin.yaml --db /tmp/gel_skin.sqlite     # about a minute
#   needlesteer results /tmp/gel_skin.sqlite
#
# The trajectory starts on the skin's outer face (the entry point, centre of the skin's x- face)
# and is 10 cm long: 1 cm of skin, the 5 mm gap, 8.5 cm of gel. Targets lie in the gel; the path
# stays inside it from its surface on.

base: gel_straight.yaml

study:
  description: "Skin + gap + gel, straight 10 cm trajectories, open loop vs iso-constraint"
  trials: 3

tissue:
  skin:
    thickness: 10 mm              # x in [-15, -5] mm: 2 x 4 x 4 cells, 192 tets
    gap: 5 mm
    cells: 2
    clamp: rim                    # held at its four edges, moving with the gel's clamp
    material:
      young_modulus: 20 kPa       # paper IV.D
      poisson_ratio: 0.3

start:
  entry_face: x-                  # the skin's outer face (the gel's x- face is behind it)

variants:
  - name: open-loop
    controller: {kind: open-loop}
  - name: iso-constraint
    controller: {kind: iso-constraint}
  - name: fcn                     # the gel's model (studies/dataset_gel.yaml has no skin)
    controller: {kind: fcn, model: ../models/gel_fcn.nsmodel}
  - name: fcn-guarded             # with its out-of-distribution guard (controller.guard)
    controller:
      {kind: fcn, model: ../models/gel_fcn.nsmodel, guard: {enabled: true}}

record:
  every: 5                        # every 100 ms
  shape_every: 0
