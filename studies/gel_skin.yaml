# Gel behind a skin layer (paper IV.D's two bodies on the gel phantom): the needle punctures a
# 10 mm skin (E 20 kPa, nu 0.3, held at its rim), crosses a 5 mm gap unconstrained, then contacts
# and punctures the gel (E 15 kPa). Open loop vs iso-constraint on the same few trials.
#
#   needlesteer study studies/gel_skin.yaml --db /tmp/gel_skin.sqlite     # about a minute
#   needlesteer results /tmp/gel_skin.sqlite
#
# The trajectory starts on the skin's outer face (the entry point, centre of the skin's x- face)
# and is 10 cm long: 1 cm of skin, the 5 mm gap, 8.5 cm of gel. Targets lie in the gel; the path
# stays inside it from its surface on.

study:
  description: "Skin + gap + gel, straight 10 cm trajectories, open loop vs iso-constraint"
  seed: 2024
  trials: 3

tissue:
  mesh:
    source: box
    size: [12 cm, 8 cm, 8 cm]     # x is the insertion axis; the gel's entry face is x = 0
    origin: [0, -4 cm, -4 cm]
    cells_x: 10                   # 960 gel tets
    cells_y: 4
    cells_z: 4
    split: mirrored
  material:
    young_modulus: 15 kPa
    poisson_ratio: 0.45
  clamp: y-                       # the gel rests on its bottom face
  skin:
    thickness: 10 mm              # x in [-15, -5] mm: 2 x 4 x 4 cells, 192 tets
    gap: 5 mm
    cells: 2
    clamp: rim                    # held at its four edges, moving with the gel's clamp
    material:
      young_modulus: 20 kPa       # paper IV.D
      poisson_ratio: 0.3

needle:
  length: 15 cm
  nodes: 13

start:
  entry_face: x-                  # the skin's outer face (the gel's x- face is behind it)
  direction: [1, 0, 0]
  orientation: trajectory
  tip_offset: 2 mm

trajectory:
  shape: straight
  length: 10 cm
  target_speed: 2 mm/s

targets:
  max_angle: 20 deg

insertion:
  constraint_spacing: 10 mm
  friction: coulomb

robot:
  kind: ideal
  max_linear_speed: 5 mm/s
  max_angular_speed: 0.2 rad/s

controller:
  kind: iso-constraint
  weights:
    position: 1
    theta1: 0.02
    theta2: 0.005
    rcm: 0.1                      # soft, as gel_straight: the controllers steer by pushing the
                                  # tissue (here the skin) at the entry point
    rcm_radius: 1 mm              # the RCM weight doubles at a 1 mm entry push
  look_ahead: 20 mm

variants:
  - name: open-loop
    controller: {kind: open-loop}
  - name: iso-constraint
    controller: {kind: iso-constraint}

record:
  every: 5                        # every 100 ms
  shape_every: 0
