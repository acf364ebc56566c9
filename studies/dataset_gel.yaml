# Learning dataset for the gel (paper III.A.1, Fig. 4): expert insertions to 500 targets
# equally distributed (a 25 x 20 grid of directions) in the far part of the gel, from one entry
# point, each from both start poses of the paper: the needle along the trajectory (straight
# insertion) and the needle normal to the gel face (the bending the network must learn to
# undo) = 1000 insertions; past the paper, the same targets in a moving gel (500 more). Every
# control step stores a learning sample (EEF pose, T, the geometry of the needle-frame layout,
# the expert's Delta X; table `sample`, view `dataset_sample`) for `needlesteer train`.
#
# Domain randomization: each insertion draws its gel (stiffness, shaft friction), needle radius,
# insertion speed and entry point, and in the moving gel its motion (any direction, amplitude,
# period, phase), from the ranges below (docs/cli.md#drawn-values; each trial's values are in
# table trial_parameter). A network trained on one gel and one motion ends millimetres off on
# another motion (docs/results/2026-12-24-drawn-parameters.md); the evaluation studies'
# settings (15 kPa, mu 0.3, 0.723 mm, 2 mm/s, the centre, a z motion of 2 mm and 4 s) are inside.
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
# The mesh, needle length, trajectory length, robot and controller settings are gel_straight.yaml's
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

tissue:
  material:
    young_modulus: {log_uniform: [5 kPa, 50 kPa]}   # gels from very soft to firm (gel_straight: 15 kPa)

needle:
  outer_radius: {uniform: [0.578 mm, 0.868 mm]}     # +-20% about gel_straight's 0.723 mm

start:
  entry_point: {uniform: [[0, -5 mm, -5 mm], [0, 5 mm, 5 mm]]}   # anywhere in a 10 mm square about the face's centre

trajectory:
  target_speed: {uniform: [1 mm/s, 3 mm/s]}         # gel_straight: 2 mm/s

insertion:
  friction_coefficient: {uniform: [0.1, 0.5]}       # Coulomb mu of the shaft (gel_straight: 0.3)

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
  - name: moving-gel              # past the paper: a moving gel, the needle along the trajectory;
    tissue:                       # without it the network never sees the target's step carry the
      motion:                     # gel's motion, and diverges driving the moving gel
        waveform: sine
        direction: {unit_vector: any}             # the clamp's motion along any axis
        amplitude: {uniform: [0, 4 mm]}
        period: {uniform: [3 s, 8 s]}
        phase: {uniform: [-3.14159, 3.14159]}
        max_speed: 4 mm/s         # 80% of robot.max_linear_speed: a larger amplitude is scaled down
                                  # so the robot can follow the clamp (2 pi a / T <= 4 mm/s)

record:
  every: 25                       # the time series every 0.5 s (the samples hold every step)
  shape_every: 0                  # no needle shapes

dataset:
  record: true                    # one learning sample per control step (table sample)
  every: 1                        # about 3.8 million samples; the training file takes the paper's
                                  # 1,000,000 (data.max_samples)
