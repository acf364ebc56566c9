# A steerability map (issue 13 part 3): how tight a curve a stiff needle steered only at its base
# can follow, and how that depends on the tissue. End error against the trajectory's curvature
# (0.2 to 5 1/m: arc radius 5 m to 20 cm) and the tissue's stiffness (5, 15, 50 kPa) for
# obj-constraint, iso-constraint and the fcn (trained on the 15 kPa gel: on 5 and 50 kPa its
# model is also not the world). Each variant draws arcs of one curvature (min = max) in a plane
# drawn per trial, 10 cm along the arc, from the same entry as gel_curved.yaml.
#
#   needlesteer study studies/steerability_gel.yaml      # 45 variants x 20 trials -> results/steerability_gel.sqlite
#   needlesteer figures results/steerability_gel.sqlite --only steerability   # -> steerability.png + .csv
#
# The shaft points' lateral rows are rigid here (no insertion.shaft_lateral_stiffness), as when
# README's numbers for this study were measured; so the fcn variants use the model trained with
# rigid rows, models/gel_fcn_rigid.nsmodel. gel_straight/curved/moving.yaml and models/gel_fcn.nsmodel
# have the lateral spring (README, "Learning by example").
#
# Values are SI numbers or strings with units ("8 kPa", "2 mm/s"); see schema/study.md.

study:
  description: "Steerability map: gel arcs of curvature 0.2-5 1/m in 5-50 kPa tissue, iso / obj / fcn (issue 13)"
  seed: 2024
  trials: 20                      # per cell: 45 variants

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
  shape: arc                      # circular arc, tangent to the entry direction at the entry point
  min_curvature: 0.2              # 1/m: each variant sets both to its one curvature
  max_curvature: 0.2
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

variants:                         # identical trials (arc planes, seeds) for every variant; name: controller-k<curvature, 1/m>-E<kPa>
  - {name: obj-k0_2-E5, controller: {kind: obj-constraint}, trajectory: {min_curvature: 0.2, max_curvature: 0.2}, tissue: {material: {young_modulus: 5 kPa}}}
  - {name: obj-k0_5-E5, controller: {kind: obj-constraint}, trajectory: {min_curvature: 0.5, max_curvature: 0.5}, tissue: {material: {young_modulus: 5 kPa}}}
  - {name: obj-k1-E5, controller: {kind: obj-constraint}, trajectory: {min_curvature: 1, max_curvature: 1}, tissue: {material: {young_modulus: 5 kPa}}}
  - {name: obj-k2-E5, controller: {kind: obj-constraint}, trajectory: {min_curvature: 2, max_curvature: 2}, tissue: {material: {young_modulus: 5 kPa}}}
  - {name: obj-k5-E5, controller: {kind: obj-constraint}, trajectory: {min_curvature: 5, max_curvature: 5}, tissue: {material: {young_modulus: 5 kPa}}}
  - {name: obj-k0_2-E15, controller: {kind: obj-constraint}, trajectory: {min_curvature: 0.2, max_curvature: 0.2}}
  - {name: obj-k0_5-E15, controller: {kind: obj-constraint}, trajectory: {min_curvature: 0.5, max_curvature: 0.5}}
  - {name: obj-k1-E15, controller: {kind: obj-constraint}, trajectory: {min_curvature: 1, max_curvature: 1}}
  - {name: obj-k2-E15, controller: {kind: obj-constraint}, trajectory: {min_curvature: 2, max_curvature: 2}}
  - {name: obj-k5-E15, controller: {kind: obj-constraint}, trajectory: {min_curvature: 5, max_curvature: 5}}
  - {name: obj-k0_2-E50, controller: {kind: obj-constraint}, trajectory: {min_curvature: 0.2, max_curvature: 0.2}, tissue: {material: {young_modulus: 50 kPa}}}
  - {name: obj-k0_5-E50, controller: {kind: obj-constraint}, trajectory: {min_curvature: 0.5, max_curvature: 0.5}, tissue: {material: {young_modulus: 50 kPa}}}
  - {name: obj-k1-E50, controller: {kind: obj-constraint}, trajectory: {min_curvature: 1, max_curvature: 1}, tissue: {material: {young_modulus: 50 kPa}}}
  - {name: obj-k2-E50, controller: {kind: obj-constraint}, trajectory: {min_curvature: 2, max_curvature: 2}, tissue: {material: {young_modulus: 50 kPa}}}
  - {name: obj-k5-E50, controller: {kind: obj-constraint}, trajectory: {min_curvature: 5, max_curvature: 5}, tissue: {material: {young_modulus: 50 kPa}}}

  - {name: iso-k0_2-E5, controller: {kind: iso-constraint}, trajectory: {min_curvature: 0.2, max_curvature: 0.2}, tissue: {material: {young_modulus: 5 kPa}}}
  - {name: iso-k0_5-E5, controller: {kind: iso-constraint}, trajectory: {min_curvature: 0.5, max_curvature: 0.5}, tissue: {material: {young_modulus: 5 kPa}}}
  - {name: iso-k1-E5, controller: {kind: iso-constraint}, trajectory: {min_curvature: 1, max_curvature: 1}, tissue: {material: {young_modulus: 5 kPa}}}
  - {name: iso-k2-E5, controller: {kind: iso-constraint}, trajectory: {min_curvature: 2, max_curvature: 2}, tissue: {material: {young_modulus: 5 kPa}}}
  - {name: iso-k5-E5, controller: {kind: iso-constraint}, trajectory: {min_curvature: 5, max_curvature: 5}, tissue: {material: {young_modulus: 5 kPa}}}
  - {name: iso-k0_2-E15, controller: {kind: iso-constraint}, trajectory: {min_curvature: 0.2, max_curvature: 0.2}}
  - {name: iso-k0_5-E15, controller: {kind: iso-constraint}, trajectory: {min_curvature: 0.5, max_curvature: 0.5}}
  - {name: iso-k1-E15, controller: {kind: iso-constraint}, trajectory: {min_curvature: 1, max_curvature: 1}}
  - {name: iso-k2-E15, controller: {kind: iso-constraint}, trajectory: {min_curvature: 2, max_curvature: 2}}
  - {name: iso-k5-E15, controller: {kind: iso-constraint}, trajectory: {min_curvature: 5, max_curvature: 5}}
  - {name: iso-k0_2-E50, controller: {kind: iso-constraint}, trajectory: {min_curvature: 0.2, max_curvature: 0.2}, tissue: {material: {young_modulus: 50 kPa}}}
  - {name: iso-k0_5-E50, controller: {kind: iso-constraint}, trajectory: {min_curvature: 0.5, max_curvature: 0.5}, tissue: {material: {young_modulus: 50 kPa}}}
  - {name: iso-k1-E50, controller: {kind: iso-constraint}, trajectory: {min_curvature: 1, max_curvature: 1}, tissue: {material: {young_modulus: 50 kPa}}}
  - {name: iso-k2-E50, controller: {kind: iso-constraint}, trajectory: {min_curvature: 2, max_curvature: 2}, tissue: {material: {young_modulus: 50 kPa}}}
  - {name: iso-k5-E50, controller: {kind: iso-constraint}, trajectory: {min_curvature: 5, max_curvature: 5}, tissue: {material: {young_modulus: 50 kPa}}}

  - {name: fcn-k0_2-E5, controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}, trajectory: {min_curvature: 0.2, max_curvature: 0.2}, tissue: {material: {young_modulus: 5 kPa}}}
  - {name: fcn-k0_5-E5, controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}, trajectory: {min_curvature: 0.5, max_curvature: 0.5}, tissue: {material: {young_modulus: 5 kPa}}}
  - {name: fcn-k1-E5, controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}, trajectory: {min_curvature: 1, max_curvature: 1}, tissue: {material: {young_modulus: 5 kPa}}}
  - {name: fcn-k2-E5, controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}, trajectory: {min_curvature: 2, max_curvature: 2}, tissue: {material: {young_modulus: 5 kPa}}}
  - {name: fcn-k5-E5, controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}, trajectory: {min_curvature: 5, max_curvature: 5}, tissue: {material: {young_modulus: 5 kPa}}}
  - {name: fcn-k0_2-E15, controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}, trajectory: {min_curvature: 0.2, max_curvature: 0.2}}
  - {name: fcn-k0_5-E15, controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}, trajectory: {min_curvature: 0.5, max_curvature: 0.5}}
  - {name: fcn-k1-E15, controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}, trajectory: {min_curvature: 1, max_curvature: 1}}
  - {name: fcn-k2-E15, controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}, trajectory: {min_curvature: 2, max_curvature: 2}}
  - {name: fcn-k5-E15, controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}, trajectory: {min_curvature: 5, max_curvature: 5}}
  - {name: fcn-k0_2-E50, controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}, trajectory: {min_curvature: 0.2, max_curvature: 0.2}, tissue: {material: {young_modulus: 50 kPa}}}
  - {name: fcn-k0_5-E50, controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}, trajectory: {min_curvature: 0.5, max_curvature: 0.5}, tissue: {material: {young_modulus: 50 kPa}}}
  - {name: fcn-k1-E50, controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}, trajectory: {min_curvature: 1, max_curvature: 1}, tissue: {material: {young_modulus: 50 kPa}}}
  - {name: fcn-k2-E50, controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}, trajectory: {min_curvature: 2, max_curvature: 2}, tissue: {material: {young_modulus: 50 kPa}}}
  - {name: fcn-k5-E50, controller: {kind: fcn, model: ../models/gel_fcn_rigid.nsmodel}, trajectory: {min_curvature: 5, max_curvature: 5}, tissue: {material: {young_modulus: 50 kPa}}}

record:
  every: 1                        # every 20 ms step of the time series
  shape_every: 50                 # the needle shape once a second
