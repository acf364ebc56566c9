# Gel phantom, moving, straight trajectory (paper IV.B, Fig. 8 third column): the clamped face
# follows a sine, the gel, trajectory and target move with it; obj-constraint vs iso-constraint
# and the fcn on the same 200 trials. Everything else is gel_straight.yaml's.
#
#   needlesteer validate studies/gel_moving.yaml        # check it, print every resolved key
#   needlesteer study studies/gel_moving.yaml           # -> results/gel_moving.sqlite

base: gel_straight.yaml

study:
  description: "Moving gel phantom, straight 10 cm trajectories (paper IV.B)"

tissue:
  motion:
    waveform: sine                # the clamped face moves; the gel follows
    amplitude: 2 mm               # peak: at 4 s its speed stays under the robot's 5 mm/s
    period: 4 s
    direction: [0, 0, 1]          # lateral to the insertion axis

variants:                         # gel_straight's without the open-loop baseline
  - name: obj-constraint          # Baksic 2020 (paper ref. [19])
    controller: {kind: obj-constraint}
  - name: iso-constraint          # Ha 2024 (paper ref. [20])
    controller: {kind: iso-constraint}
  - name: fcn                     # the paper's learned controller (III.B)
    controller: {kind: fcn, model: ../models/gel_fcn.nsmodel}
  - name: fcn-guarded             # the fcn with its out-of-distribution guard: obj-constraint commands
    controller:                   # the steps whose input the network does not know (controller.guard)
      {kind: fcn, model: ../models/gel_fcn.nsmodel, guard: {enabled: true}}
