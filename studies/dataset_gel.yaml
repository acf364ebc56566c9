# Learning dataset for the gel (paper III.A.1, Fig. 4): expert insertions to 500 targets
# equally distributed (a 25 x 20 grid of directions) in the far part of the gel, from one entry
# point, each from both start poses of the paper: the needle along the trajectory (straight
# insertion) and the needle normal to the gel face (the bending the network must learn to
# undo) = 1000 insertions; past the paper, the same targets in gel_moving's moving gel (500
# more). Every control step stores a learning sample (EEF pose, T, the
# geometry of the needle-frame layout, the expert's Delta X; table `sample`, view
# `dataset_sample`) for `needlesteer train`.
#
# The expert is obj-constraint, not the paper's iso-constraint (`--set
# controller.kind=iso-constraint` gives the paper's dataset): iso-constraint's lateral commands
# flip sign from one period to the next (its one-period Jacobian), so its Delta X is not a
# function of what the network sees; obj-constraint's commands are smooth (README, "Learning").
#
#   needlesteer study studies/dataset_gel.yaml          # -> results/dataset_gel.sqlite
#   sqlite3 results/dataset_gel.sqlite 'select variant, count(*) from dataset_sample group by 1'
#   needlesteer train studies/train_gel_fcn.yaml
#
# The material, needle, trajectory length, robot and controller settings are gel_straight.yaml's,
# so the learned controller is trained on the setting it is evaluated in.

study:
  description: "Learning dataset: obj-constraint insertions to a 25 x 20 grid of gel targets, two start poses (paper III.A.1) and the moving gel"
  seed: 7
  trials: 500                     # per variant: one per grid target (paper III.A.1: 500 targets)

tissue:
  mesh:
    source: box
    size: [12 cm, 8 cm, 8 cm]     # x is the insertion axis; the entry face is x = 0
    origin: [0, -4 cm, -4 cm]
    cells_x: 10                   # 10 x 4 x 4 cells x 6 tets = 960 tets (Table II: ~1000)
    cells_y: 4                    # even: the entry point is a node on a mirror plane
    cells_z: 4
    split: mirrored               # the mesh is mirror symmetric about y = 0 and z = 0
  material:
    young_modulus: 15 kPa         # soft gelatin
    poisson_ratio: 0.45
    density: 1000 kg/m^3
  clamp: y-                       # the gel rests on its bottom face
  motion:
    waveform: none                # static gel (gel_moving uses a sine here)

needle:
  length: 15 cm
  nodes: 13                       # paper IV.B
  young_modulus: 200 GPa
  poisson_ratio: 0.3
  outer_radius: 0.723 mm

start:
  entry_point: [0, 0, 0]          # centre of the entry face
  direction: [1, 0, 0]
  orientation: trajectory         # the variants below run both start poses of paper III.A.1
  tip_offset: 2 mm                # the tip starts just outside the gel

trajectory:
  shape: straight
  length: 10 cm                   # paper IV.B
  target_speed: 2 mm/s            # the virtual target slides along the path

targets:
  sampling: grid                  # equally distributed, not random: no evaluation target (random
  grid_u: 25                      # draws in the 20 deg cone of gel_*.yaml) is a dataset target;
  grid_v: 20                      # trial i takes cell (309 i) mod 500, so any first trials spread
  max_angle: 20 deg               # deflection angles -20..20 deg about both axes normal to the entry
                                  # direction: the far part of the gel (paper Fig. 4)

simulation:
  dt: 20 ms                       # 50 Hz control period

insertion:
  constraint_spacing: 10 mm       # paper IV.C
  friction: coulomb
  friction_coefficient: 0.3
  shaft_lateral_stiffness: 100 N/mm   # the tissue's give around the shaft: rigid lateral rows can lock (README, "Learning")

robot:
  kind: ideal                     # gel experiments: the EEF reaches the command within the limits
  max_linear_speed: 5 mm/s
  max_angular_speed: 0.2 rad/s

controller:
  kind: obj-constraint            # the expert (paper III.A used iso-constraint: see the top)
  weights:
    position: 1                   # e_p (m)
    theta1: 0.01                  # m per rad (the studies': 0.02): the expert's weights, below
    theta2: 0.005                 # m per rad: base axis vs entry-point vector
    rcm: 0.05                     # e_rcm (m), soft (the studies': 0.1). The expert weighs angle and entry
                                  # push half as much as the evaluation studies' obj-constraint does:
                                  # 16 trials (seed 2024's first), obj end error mean (max) / entry
                                  # push, mm: gel_straight 0.053 (0.070) / 0.29 with 0.02 and 0.1,
                                  # 0.025 (0.039) / 0.42 with these (iso-constraint: 0.030 over 200);
                                  # gel_curved 0.37 (0.67) / 0.57 and 0.20 (0.38) / 0.84. The network
                                  # ends where its expert ends (README, "Learning by example")
    rcm_radius: 1 mm              # the RCM weight doubles at a 1 mm entry push, x10 at 3 mm: keeps
                                  # the push small (without it iso swung the base on targets near
                                  # the clamped bottom: the worst 8 straight trials pushed 2-7 mm)
  look_ahead: 20 mm               # theta_1 aims 20 mm down the path from the tip (pure pursuit)

variants:                         # the two start poses (paper III.A.1) and the moving gel, same 500 targets
  - name: along-trajectory        # the needle on the line of the trajectory: straight insertion
    start: {orientation: trajectory}
  - name: normal-to-face          # the needle normal to the entry face: bending and non-linearity
    start: {orientation: normal}
  - name: moving-gel              # past the paper: gel_moving's gel (the clamped face 2 mm peak, 4 s
    tissue:                       # period), the needle along the trajectory. Without it the network
      motion: {waveform: sine, amplitude: 2 mm, period: 4 s, direction: [0, 0, 1]}
                                  # never sees the target's step carry the gel's motion and, driving
                                  # the moving gel, diverged in 53 of 100 roll-outs (README)

record:
  every: 25                       # the time series every 0.5 s (the samples hold every step)
  shape_every: 0                  # no needle shapes

dataset:
  record: true                    # one learning sample per control step (table sample)
  every: 1                        # 1500 insertions x ~2550 steps: ~3.8 million samples; the
                                  # training file takes the paper's 1,000,000 (data.max_samples)
