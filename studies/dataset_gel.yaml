# Learning dataset for the gel (paper III.A.1, Fig. 4): expert insertions to 500 targets
# equally distributed (a 25 x 20 grid of directions) in the far part of the gel, from one entry
# point, each from both start poses of the paper: the needle along the trajectory (straight
# insertion) and the needle normal to the gel face (the bending the network must learn to
# undo) = 1000 insertions; past the paper, the same targets in gel_moving's moving gel (500
# more). Every control step stores a learning sample (EEF pose, T, the geometry of the
# needle-frame layout, the expert's Delta X; table `sample`, view `dataset_sample`) for
# `needlesteer train`.
#
# The expert is obj-constraint, not the paper's iso-constraint (`--set
# controller.kind=iso-constraint` gives the paper's dataset): iso-constraint's lateral commands
# flip sign from one period to the next (its one-period Jacobian), so its Delta X is not a
# function of what the network sees; obj-constraint's commands are smooth (docs/learning.md).
#
#   needlesteer study studies/dataset_gel.yaml          # -> results/dataset_gel.sqlite
#   sqlite3 results/dataset_gel.sqlite 'select variant, count(*) from dataset_sample group by 1'
#   needlesteer train studies/train_gel_fcn.yaml
#
# The material, needle, trajectory length, robot and controller settings are gel_straight.yaml's
# (its base), so the learned controller is trained on the setting it is evaluated in.

base: gel_straight.yaml

study:
  description: "Learning dataset: obj-constraint insertions to a 25 x 20 grid of gel targets, two start poses (paper III.A.1) and the moving gel"
  seed: 7
  trials: 500                     # per variant: one per grid target (paper III.A.1: 500 targets)

targets:
  sampling: grid                  # equally distributed, not random: no evaluation target (random
  grid_u: 25                      # draws in the 20 deg cone of gel_*.yaml) is a dataset target;
  grid_v: 20                      # trial i takes cell (309 i) mod 500, so any first trials spread;
                                  # gel_straight's max_angle: deflections -20..20 deg about both
                                  # axes normal to the entry direction (paper Fig. 4)

controller:
  kind: obj-constraint            # the expert (paper III.A used iso-constraint: see the top)
  weights:
    theta1: 0.01                  # m per rad (the studies': 0.02) and
    rcm: 0.05                     # e_rcm (m) (the studies': 0.1): the expert weighs angle and entry
                                  # push half as much as the evaluation studies' obj-constraint, and
                                  # ends closer; the network ends where its expert ends
                                  # (numbers: docs/results/2026-12-21-gel-learning.md)

variants:                         # the two start poses (paper III.A.1) and the moving gel, same 500 targets
  - name: along-trajectory        # the needle on the line of the trajectory: straight insertion
    start: {orientation: trajectory}
  - name: normal-to-face          # the needle normal to the entry face: bending and non-linearity
    start: {orientation: normal}
  - name: moving-gel              # past the paper: gel_moving's gel, the needle along the trajectory;
    tissue:                       # without it the network never sees the target's step carry the
                                  # gel's motion, and diverges driving the moving gel
      motion: {waveform: sine, amplitude: 2 mm, period: 4 s, direction: [0, 0, 1]}

record:
  every: 25                       # the time series every 0.5 s (the samples hold every step)
  shape_every: 0                  # no needle shapes

dataset:
  record: true                    # one learning sample per control step (table sample)
  every: 1                        # about 3.8 million samples; the training file takes the paper's
                                  # 1,000,000 (data.max_samples)
