# Controller model != world (issue 13 part 2): the straight gel insertion of gel_straight.yaml
# where the controller's model of the tissue is not the tissue. In the paper the inverse
# simulation (the controller's model) and the direct one (the world) are different programs; a
# surgeon's model never matches the patient.
#
# Every controller believes the study's base gel (15 kPa, Coulomb mu 0.3, shaft grip 1 N/m) and
# meets a world that is not it: the world's Young's modulus is 15 kPa / r for a ratio r =
# controller's E / world's E of 0.5, 0.75, 1, 1.5, 2 (30, 20, 15, 10, 7.5 kPa), its friction 1/r
# times the base for r = 0.5, 2. iso- and obj-constraint hold the base as their
# controller.internal_model (the world's values times r; state synchronized from the world at
# every step); the fcn's model is its training data, the base gel (studies/dataset_gel.yaml).
# So all three controllers meet the same seven worlds with the same belief. The *-matched
# variants run iso and obj in the six other worlds with a model that is that world: the figure
# draws them beside the mismatched boxes ("model = world").
#
#   needlesteer study studies/mismatch_gel.yaml          # 33 variants x 20 trials -> results/mismatch_gel.sqlite
#   needlesteer figures results/mismatch_gel.sqlite --only mismatch   # -> mismatch.png + .csv
#
# The shaft points' lateral rows are rigid here (no insertion.shaft_lateral_stiffness), as when
# README's numbers for this study were measured; so the fcn variants use the model trained with
# rigid rows, models/gel_fcn_rigid.nsmodel. gel_straight/curved/moving.yaml and models/gel_fcn.nsmodel
# have the lateral spring (README, "Learning by example").
#
# Values are SI numbers or strings with units ("8 kPa", "2 mm/s"); see schema/study.md.

study:
  description: "Straight gel insertions where the controller's model is not the world: E and friction ratios 0.5-2 (issue 13)"
  seed: 2024
  trials: 20                      # per variant: 33 variants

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
  orientation: trajectory         # needle along the trajectory (paper III.A.1, second start pose)
                                  # "normal" (bending needed) is the data-collection pose: measured
                                  # iso end error 17 mm over 4 trials; the stiff needle cannot turn
                                  # 0.1-0.35 rad inside the gel by base motion alone
  tip_offset: 2 mm                # the tip starts just outside the gel

trajectory:
  shape: straight
  length: 10 cm                   # paper IV.B
  target_speed: 2 mm/s            # the virtual target slides along the path

targets:
  max_angle: 20 deg               # targets in a cone around the entry direction

simulation:
  dt: 20 ms                       # 50 Hz control period

insertion:
  constraint_spacing: 10 mm       # paper IV.C
  friction: coulomb
  friction_coefficient: 0.3

robot:
  kind: ideal                     # gel experiments: the EEF reaches the command within the limits
  max_linear_speed: 5 mm/s
  max_angular_speed: 0.2 rad/s

controller:
  kind: iso-constraint            # the variants below compare both inverse-FE controllers
  weights:
    position: 1                   # e_p (m)
    theta1: 0.02                  # m per rad: 1 rad of tip misalignment counts like 20 mm
    theta2: 0.005                 # m per rad: base axis vs entry-point vector
    rcm: 0.1                      # e_rcm (m): soft; the controllers steer by pushing the tissue at
                                  # the entry. Measured, 8 trials, iso end error / entry push (mm),
                                  # straight and curved: rcm 5 0.26 / 0.00, 1.29 / -; 0.1 0.05 / 0.19,
                                  # 0.29 / 0.64; 0.05 0.03 / 0.25, 0.24 / 2.4
    rcm_radius: 1 mm              # the RCM weight doubles at a 1 mm entry push, x10 at 3 mm: keeps
                                  # the push small (without it iso swung the base on targets near
                                  # the clamped bottom: the worst 8 straight trials pushed 2-7 mm)
  look_ahead: 20 mm               # theta_1 aims 20 mm down the path from the tip (pure pursuit)

variants:                         # identical trials (targets, seeds) for every variant; name: controller-<E or mu><ratio>
  - {name: obj-E0_5, controller: {kind: obj-constraint, internal_model: {young_modulus_scale: 0.5}}, tissue: {material: {young_modulus: 30 kPa}}}
  - {name: obj-E0_75, controller: {kind: obj-constraint, internal_model: {young_modulus_scale: 0.75}}, tissue: {material: {young_modulus: 20 kPa}}}
  - {name: obj-E1, controller: {kind: obj-constraint}}
  - {name: obj-E1_5, controller: {kind: obj-constraint, internal_model: {young_modulus_scale: 1.5}}, tissue: {material: {young_modulus: 10 kPa}}}
  - {name: obj-E2, controller: {kind: obj-constraint, internal_model: {young_modulus_scale: 2}}, tissue: {material: {young_modulus: 7.5 kPa}}}
  - {name: obj-mu0_5, controller: {kind: obj-constraint, internal_model: {friction_scale: 0.5}}, insertion: {friction_coefficient: 0.6, shaft_grip: 2 N/m}}
  - {name: obj-mu2, controller: {kind: obj-constraint, internal_model: {friction_scale: 2}}, insertion: {friction_coefficient: 0.15, shaft_grip: 0.5 N/m}}

  - {name: iso-E0_5, controller: {kind: iso-constraint, internal_model: {young_modulus_scale: 0.5}}, tissue: {material: {young_modulus: 30 kPa}}}
  - {name: iso-E0_75, controller: {kind: iso-constraint, internal_model: {young_modulus_scale: 0.75}}, tissue: {material: {young_modulus: 20 kPa}}}
  - {name: iso-E1, controller: {kind: iso-constraint}}
  - {name: iso-E1_5, controller: {kind: iso-constraint, internal_model: {young_modulus_scale: 1.5}}, tissue: {material: {young_modulus: 10 kPa}}}
  - {name: iso-E2, controller: {kind: iso-constraint, internal_model: {young_modulus_scale: 2}}, tissue: {material: {young_modulus: 7.5 kPa}}}
  - {name: iso-mu0_5, controller: {kind: iso-constraint, internal_model: {friction_scale: 0.5}}, insertion: {friction_coefficient: 0.6, shaft_grip: 2 N/m}}
  - {name: iso-mu2, controller: {kind: iso-constraint, internal_model: {friction_scale: 2}}, insertion: {friction_coefficient: 0.15, shaft_grip: 0.5 N/m}}

  # matched references: the same worlds with a model that is the world (ratio 1), so the figure
  # separates what the mismatch costs from what the stiffer or softer world costs
  - {name: obj-E0_5-matched, controller: {kind: obj-constraint}, tissue: {material: {young_modulus: 30 kPa}}}
  - {name: obj-E0_75-matched, controller: {kind: obj-constraint}, tissue: {material: {young_modulus: 20 kPa}}}
  - {name: obj-E1_5-matched, controller: {kind: obj-constraint}, tissue: {material: {young_modulus: 10 kPa}}}
  - {name: obj-E2-matched, controller: {kind: obj-constraint}, tissue: {material: {young_modulus: 7.5 kPa}}}
  - {name: obj-mu0_5-matched, controller: {kind: obj-constraint}, insertion: {friction_coefficient: 0.6, shaft_grip: 2 N/m}}
  - {name: obj-mu2-matched, controller: {kind: obj-constraint}, insertion: {friction_coefficient: 0.15, shaft_grip: 0.5 N/m}}
  - {name: iso-E0_5-matched, controller: {kind: iso-constraint}, tissue: {material: {young_modulus: 30 kPa}}}
  - {name: iso-E0_75-matched, controller: {kind: iso-constraint}, tissue: {material: {young_modulus: 20 kPa}}}
  - {name: iso-E1_5-matched, controller: {kind: iso-constraint}, tissue: {material: {young_modulus: 10 kPa}}}
  - {name: iso-E2-matched, controller: {kind: iso-constraint}, tissue: {material: {young_modulus: 7.5 kPa}}}
  - {name: iso-mu0_5-matched, controller: {kind: iso-constraint}, insertion: {friction_coefficient: 0.6, shaft_grip: 2 N/m}}
  - {name: iso-mu2-matched, controller: {kind: iso-constraint}, insertion: {friction_coefficient: 0.15, shaft_grip: 0.5 N/m}}

  - {name: fcn-E0_5, controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}, tissue: {material: {young_modulus: 30 kPa}}}
  - {name: fcn-E0_75, controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}, tissue: {material: {young_modulus: 20 kPa}}}
  - {name: fcn-E1, controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}}
  - {name: fcn-E1_5, controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}, tissue: {material: {young_modulus: 10 kPa}}}
  - {name: fcn-E2, controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}, tissue: {material: {young_modulus: 7.5 kPa}}}
  - {name: fcn-mu0_5, controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}, insertion: {friction_coefficient: 0.6, shaft_grip: 2 N/m}}
  - {name: fcn-mu2, controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}, insertion: {friction_coefficient: 0.15, shaft_grip: 0.5 N/m}}

record:
  every: 1                        # every 20 ms step of the time series
  shape_every: 50                 # the needle shape once a second
