# Gel phantom, static, curved trajectory (paper IV.B, Fig. 8 second column): obj-constraint vs
# iso-constraint and the fcn on the same 200 trials. Each trial draws a circular arc from the
# entry point, tangent to the entry direction, 10 cm long along the arc; the arc's plane and
# curvature are drawn per trial. Everything else is gel_straight.yaml's.
#
#   needlesteer validate studies/gel_curved.yaml        # check it, print every resolved key
#   needlesteer study studies/gel_curved.yaml           # -> results/gel_curved.sqlite

base: gel_straight.yaml

study:
  description: "Gel phantom, static tissue, curved 10 cm trajectories (paper IV.B)"

trajectory:
  shape: arc                      # circular arc, tangent to the entry direction at the entry point
  min_curvature: 0.2              # 1/m (radius 5 m)
  max_curvature: 0.5              # 1/m (radius 2 m): base motion turns the tip little at depth, so
                                  # tighter arcs end off target (steerability_gel.yaml maps how far)

variants:                         # gel_straight's without the open-loop baseline (it cannot curve)
  - name: obj-constraint          # Baksic 2020 (paper ref. [19])
    controller: {kind: obj-constraint}
  - name: iso-constraint          # Ha 2024 (paper ref. [20])
    controller: {kind: iso-constraint}
  - name: fcn                     # the paper's learned controller (III.B)
    controller: {kind: fcn, model: ../models/gel_fcn.nsmodel}
  - name: fcn-guarded             # the fcn with its out-of-distribution guard: obj-constraint commands
    controller:                   # the steps whose input the network does not know (controller.guard)
      {kind: fcn, model: ../models/gel_fcn.nsmodel, guard: {enabled: true}}
