# Learning dataset for the liver (paper III.A.2): expert insertions under respiration,
# through the abdominal wall, with the UR3e, to 500 pseudo-tumours around the intended tumour
# (the lattice of targets.sampling region_grid: 552 points 10 x 10 x 10 over a 20 mm ball, trial i
# taking point (i s) mod 552, so any first trials spread over the ball). The evaluation study's
# tumours (liver_respiration.yaml) are random draws in a 15 mm ball of the same centre: none of
# them is a dataset target. Every control step stores a learning sample for `needlesteer train`.
#
#   needlesteer study studies/dataset_liver.yaml        # -> results/dataset_liver.sqlite
#   needlesteer train studies/train_liver_rfcn.yaml     # -> models/liver_rfcn.nsmodel
#
# Everything else is liver_respiration.yaml's (its base: anatomy, respiration, robot,
# controller weights), so the network is trained in the setting it is evaluated in.
#
# Domain randomization: each insertion draws its breathing (depth 0.5-2x the study's, period
# 3-6 s, capped so the liver never outruns 60% of the robot's speed) and the stiffness of the
# liver and of the wall (+-50%), from the ranges below (docs/cli.md#drawn-values; each trial's
# values are in table trial_parameter): a network trained on one breathing knows only that one
# (the gel's numbers: docs/results/2026-12-24-drawn-parameters.md). liver_respiration.yaml's
# settings (1x, 4 s, 8 and 20 kPa) are inside.
#
# The expert is obj-constraint, as for the gel (studies/dataset_gel.yaml), not the paper's
# iso-constraint (`--set controller.kind=iso-constraint` gives the paper's dataset):
# iso-constraint's lateral commands flip sign from one period to the next, so its Delta X is not
# a function of what the network sees, and an rfcn cloned from them diverges
# (numbers: docs/results/2026-12-21-liver-respiration.md).

base: liver_respiration.yaml

study:
  description: "Learning dataset: obj-constraint insertions to 500 pseudo-tumours in the breathing liver phantom (paper III.A.2), each with its own breathing and stiffness"
  seed: 11
  trials: 500

tissue:
  material:
    young_modulus: {uniform: [4 kPa, 12 kPa]}        # liver_respiration: 8 kPa
  motion:
    amplitude_scale: {uniform: [0.5, 2]}              # times axis_amplitudes (1.3, -11.9, 3.8 mm)
    period: {uniform: [3 s, 6 s]}                     # liver_respiration: 4 s
    max_speed: 15 mm/s                                # 60% of robot.max_linear_speed (the study's breath:
                                                      # 12.8 mm/s): a deeper, faster one is scaled down to
                                                      # it; capped at 20 mm/s, 9 of 24 insertions at 17-20
                                                      # mm/s stalled, none of 28 below (numbers:
                                                      # docs/results/2026-12-25-liver-randomized.md)
  skin:
    material:
      young_modulus: {uniform: [10 kPa, 30 kPa]}     # the wall; liver_respiration: 20 kPa

targets:
  sampling: region_grid           # 500 pseudo-tumours on a lattice around the intended tumour
  grid_u: 10                      # 10 x 10 x 10 lattice over the ball's cube: 552 points in the ball
  radius: 20 mm                   # a little wider than the evaluation's 15 mm, the same centre

controller:
  kind: obj-constraint            # the expert (paper III.A.2 used iso-constraint: see the top)

variants:
  - name: expert                  # the study's controller

record:
  every: 25                       # the time series every 0.5 s (the samples hold every step)
  shape_every: 0

dataset:
  record: true                    # one learning sample per control step (table sample)
  every: 1
