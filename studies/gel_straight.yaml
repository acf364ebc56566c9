# Gel phantom, static, straight trajectory (paper IV.B, Fig. 8 first column): obj-constraint vs
# iso-constraint on the same 200 trials, with the open-loop insertion as a baseline.
#
# 200 insertions of 10 cm into a soft gelatin box clamped on its bottom face. Each trial draws
# its own straight trajectory from the entry point towards a target in the far part of the gel
# (within targets.max_angle of the entry direction); every variant runs the same 200 trials.
#
#   needlesteer validate studies/gel_straight.yaml      # check it, print every resolved key
#   needlesteer study studies/gel_straight.yaml         # -> results/gel_straight.sqlite
#
# gel_curved, gel_moving, gel_skin, dataset_gel and the sweeps inherit from this file (`base:`).
# Values are SI numbers or strings with units ("8 kPa", "2 mm/s"); see schema/study.md.

study:
  description: "Gel phantom, static tissue, straight 10 cm trajectories (paper IV.B)"
  seed: 2024
  trials: 200                     # per variant (paper IV.B)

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
  orientation: trajectory         # needle along the trajectory (paper III.A.1, second start pose):
                                  # from "normal" the stiff needle cannot turn inside the gel by base
                                  # motion alone (numbers: docs/results/README.md)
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
  spacing_elements: 1             # and at least one element apart: denser points lock the Coulomb
                                  # friction (docs/results/2026-12-22-coulomb-lock.md)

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
    rcm: 0.1                      # e_rcm (m): soft, since the controllers steer by pushing the tissue
                                  # at the entry (numbers: docs/results/2026-12-15-controller-choices.md)
    rcm_radius: 1 mm              # the RCM weight doubles at a 1 mm entry push, x10 at 3 mm: keeps the
                                  # push small on targets near the clamped bottom
  look_ahead: 20 mm               # theta_1 aims 20 mm down the path from the tip (pure pursuit)
  iso:
    step_filter: 0.5              # iso-constraint commands half the change of its least-squares step:
                                  # without it its commands oscillate and round-off moves its trials
                                  # (docs/results/2026-12-24-iso-round-off.md)

variants:                         # identical trials (targets, seeds) for every variant
  - name: open-loop               # baseline: pushes the base straight along the initial axis
    controller: {kind: open-loop}
  - name: obj-constraint          # Baksic 2020 (paper ref. [19])
    controller: {kind: obj-constraint}
  - name: iso-constraint          # Ha 2024 (paper ref. [20])
    controller: {kind: iso-constraint}
  - name: fcn                     # the paper's learned controller (III.B), trained on
    controller: {kind: fcn, model: ../models/gel_fcn.nsmodel}   # studies/dataset_gel.yaml
  - name: fcn-guarded             # the fcn with its out-of-distribution guard: obj-constraint commands
    controller:                   # the steps whose input the network does not know (controller.guard)
      {kind: fcn, model: ../models/gel_fcn.nsmodel, guard: {enabled: true}}

record:
  every: 1                        # every 20 ms step of the time series
  shape_every: 50                 # the needle shape once a second
