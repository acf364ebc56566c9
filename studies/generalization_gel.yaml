# Generalization of the learned gel controller (issue 29): conditions held apart from the
# training set's draws (studies/dataset_gel.yaml draws a motion in any direction, 0-4 mm, 3-8 s,
# E 5-50 kPa, mu 0.1-0.5, radius 0.578-0.868 mm): the gel moving along each axis and a
# diagonal with 1 and 3 mm amplitude, a softer and a stiffer gel, less and more shaft friction
# (inside those ranges, but not draws of the dataset), and three cells outside them: a needle
# thinner than any in the training set, a stiffer gel, a wider motion. In every cell the fcn, the guarded fcn
# (controller.guard: obj-constraint takes the steps whose input the network does not know) and
# the two inverse-FE controllers run the same 20 trials.
#
#   needlesteer study studies/generalization_gel.yaml     # 15 cells x 4 controllers x 20 trials
#   needlesteer figures results/generalization_gel.sqlite --only generalization
#   needlesteer results results/generalization_gel.sqlite  # the guarded variants' hand-over share
#
# Variant names are <cell>+<controller>; the figure reads them so. The still cells are
# gel_straight's gel with one thing changed; the motion cells are gel_moving's with another
# direction or amplitude (period 5 s: 3 mm peaks at 3.8 mm/s, inside the dataset's 4 mm/s cap;
# z5's 8 s: 3.9 mm/s).

base: gel_straight.yaml

study:
  description: "Generalization of the gel fcn: held-apart motions, stiffnesses, frictions and a thinner needle; fcn, fcn-guarded, iso, obj"
  seed: 4242                      # its own targets: neither the evaluation studies' (2024) nor a dataset's
  trials: 20                      # per variant: 60 variants

record:
  every: 5                        # the time series every 0.1 s (the figure reads the trial rows)
  shape_every: 0

variants:
  - sweep:
      name: "{cell}+{controller}"
      over:
        cell:
          x1: {tissue: {motion: {waveform: sine, period: 5 s, amplitude: 1 mm, direction: [1, 0, 0]}}}
          x3: {tissue: {motion: {waveform: sine, period: 5 s, amplitude: 3 mm, direction: [1, 0, 0]}}}
          y1: {tissue: {motion: {waveform: sine, period: 5 s, amplitude: 1 mm, direction: [0, 1, 0]}}}
          y3: {tissue: {motion: {waveform: sine, period: 5 s, amplitude: 3 mm, direction: [0, 1, 0]}}}
          z1: {tissue: {motion: {waveform: sine, period: 5 s, amplitude: 1 mm, direction: [0, 0, 1]}}}
          z3: {tissue: {motion: {waveform: sine, period: 5 s, amplitude: 3 mm, direction: [0, 0, 1]}}}
          d1: {tissue: {motion: {waveform: sine, period: 5 s, amplitude: 1 mm, direction: [1, 1, 1]}}}
          d3: {tissue: {motion: {waveform: sine, period: 5 s, amplitude: 3 mm, direction: [1, 1, 1]}}}
          E8: {tissue: {material: {young_modulus: 8 kPa}}}
          E30: {tissue: {material: {young_modulus: 30 kPa}}}
          mu015: {insertion: {friction_coefficient: 0.15}}
          mu045: {insertion: {friction_coefficient: 0.45}}
          # outside the training ranges: a needle 14% thinner than the thinnest (0.578 mm), a gel
          # 60% stiffer than the stiffest (50 kPa), a motion 25% wider than the widest (4 mm)
          r050: {needle: {outer_radius: 0.5 mm}}
          E80: {tissue: {material: {young_modulus: 80 kPa}}}
          z5: {tissue: {motion: {waveform: sine, period: 8 s, amplitude: 5 mm, direction: [0, 0, 1]}}}
        controller:
          obj: {controller: {kind: obj-constraint}}
          iso: {controller: {kind: iso-constraint}}
          fcn: {controller: {kind: fcn, model: ../models/gel_fcn.nsmodel}}
          fcn-guarded: {controller: {kind: fcn, model: ../models/gel_fcn.nsmodel, guard: {enabled: true}}}
