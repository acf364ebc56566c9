# Needle insertion into a breathing liver through the abdominal wall, the needle held by a UR3e
# (paper IV.D, Fig. 10-11): rfcn (the learned controller; rfcn-guarded with its out-of-distribution
# guard) vs iso-constraint (+ obj-constraint).
#
#   needlesteer study studies/dataset_liver.yaml          # expert (obj-constraint) insertions -> samples
#   studies/dagger.sh liver                               # behaviour cloning -> models/liver_rfcn.nsmodel
#   needlesteer study studies/liver_respiration.yaml      # this study -> results/liver_respiration.sqlite
#   needlesteer figures results/liver_respiration.sqlite  # Fig. 11
#   needlesteer render results/liver_respiration.sqlite --trial 0   # the scene, as Fig. 10
#
# Anatomy: the liver phantom made with the Gmsh API (src/mesh/liver_phantom.hpp, schema/study.md):
# a right and a left lobe, about 22 x 15 x 10 cm, E 8 kPa, nu 0.4 (paper IV.D), and the abdominal
# wall in front of the right lobe, 15 mm thick, 10 mm in front of the liver, E 20 kPa, nu 0.3.
# Axes: x left-right, y superior (head +), z anterior (front +). Respiration (Lujan's cos^2n) drives
# the liver's diaphragm-side surface; the wall, held at its edges, moves with it, anterior-posterior
# at half the liver's amplitude. The trajectory is the paper's two parts: skin entry point -> liver surface
# (embedded in the wall; carried across the gap) -> tumour (embedded in the liver, so the tumour
# moves with it). 200 tumours uniformly in a 15 mm ball 50 mm inside the right lobe.
# dataset_liver.yaml and dagger_liver.yaml inherit from this file (`base:`).

study:
  description: "Liver phantom with abdominal wall, respiration and the UR3e: rfcn vs iso-constraint vs obj-constraint"
  seed: 2025
  trials: 200

tissue:
  mesh:
    source: liver_phantom         # or source: gmsh, file: my_abdomen.msh, with the same group names
    mesh_size: 24 mm              # ~500 liver surface triangles (paper IV.D: 498)
    skin_mesh_size: 10 mm
    skin_path_mesh_size: 5 mm     # three elements across the wall where the needle crosses it: at
                                  # 10 mm (1.5 across) the shaft points in the wall cannot bend the
                                  # needle, and with Coulomb friction 46 of 500 dataset insertions
                                  # stall in the wall (docs/results/2026-12-22-liver-coulomb.md)
    volume: liver                 # body 0: the 3D physical group "liver"
  material:
    young_modulus: 8 kPa          # paper IV.D
    poisson_ratio: 0.4
    density: 1060 kg/m^3
  clamp: diaphragm                # the diaphragm-side surface, driven by respiration
  motion:
    waveform: lujan               # z(t) = z0 - b cos^2n(pi t / tau - phi) (docs/references.md)
    axis_amplitudes: [1.3 mm, -11.9 mm, 3.8 mm]   # peak to peak, inhale: inferior and anterior
    period: 4 s
    lujan_exponent: 2
    phase: 0 rad                  # t = 0 at the end of exhale: the tissue starts at rest
  skin:
    volume: skin                  # body 1: the 3D physical group "skin" (the abdominal wall)
    clamp: skin_rim               # held at its four edges
    motion_gain: [1, 1, 0.5]      # the wall moves with the liver, anterior-posterior at half its
                                  # amplitude: a wall that does not follow the liver's slide lets the
                                  # liver shear the needle at the wall
                                  # (numbers: docs/results/2026-12-17-liver-interface.md)
    material:
      young_modulus: 20 kPa       # paper IV.D
      poisson_ratio: 0.3

needle:
  length: 15 cm
  nodes: 13
  young_modulus: 200 GPa
  poisson_ratio: 0.3
  outer_radius: 0.723 mm

start:
  entry_face: skin_outer          # the entry point: the centre of the wall's outer face
  direction: [0, 0, -1]           # posterior, into the body
  orientation: trajectory         # the needle starts on the line of the planned trajectory
  tip_offset: 2 mm

trajectory:
  shape: straight                 # entry -> tumour; length: the tumour's distance (region targets)
  target_speed: 2 mm/s

targets:
  sampling: region                # 200 tumours uniformly in the ball (evaluation)
  centre: [-30 mm, -5 mm, 0 mm]   # 50 mm below the liver's anterior surface, right lobe
  radius: 15 mm
  max_angle: 20 deg
  boundary_margin: 5 mm

simulation:
  dt: 20 ms                       # 50 Hz control period

insertion:
  constraint_spacing: 10 mm
  friction: coulomb               # mu 0.3 on points at least one element apart: the defaults

robot:
  kind: ur3e                      # Cartesian motion controller dynamics, 20 ms latency, +-0.03 mm
  max_linear_speed: 25 mm/s       # the liver moves at up to ~15 mm/s (11.9 mm in 2 s, cos^4)
  max_angular_speed: 0.2 rad/s
  ur3e:
    latency: 20 ms                # the robot layer's defaults, stated
    repeatability: 0.03 mm
    controller_rate: 500 Hz

controller:
  kind: iso-constraint
  weights:
    position: 1
    theta1: 0.02
    theta2: 0.005
    rcm: 0.1
    rcm_radius: 1 mm
  look_ahead: 20 mm

variants:
  - name: rfcn                    # trained on insertions that draw their breathing and stiffness
    controller: {kind: rfcn, model: ../models/liver_rfcn.nsmodel}   # (studies/dataset_liver.yaml)
  - name: rfcn-guarded            # the rfcn with its out-of-distribution guard: obj-constraint commands
    controller:                   # the steps whose input the network does not know (controller.guard)
      {kind: rfcn, model: ../models/liver_rfcn.nsmodel, guard: {enabled: true}}
  - name: iso-constraint
    controller: {kind: iso-constraint}
  - name: obj-constraint
    controller: {kind: obj-constraint}

record:
  every: 5                        # every 100 ms
  shape_every: 50                 # a needle shape every second (for render)
