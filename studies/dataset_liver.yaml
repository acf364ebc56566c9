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
# Everything else is liver_respiration.yaml's (anatomy, respiration, robot, controller), so the
# network is trained in the setting it is evaluated in.
#
# The expert is obj-constraint, as for the gel (studies/dataset_gel.yaml), not the paper's
# iso-constraint (`--set controller.kind=iso-constraint` gives the
# paper's dataset): iso-constraint's lateral commands flip sign from one period to the
# next, so its Delta X is not a function of what the network sees, and an rfcn cloned from them
# diverged in 149 of 200 liver trials (README, "The liver with respiration").

study:
  description: "Learning dataset: obj-constraint insertions to 500 pseudo-tumours in the breathing liver phantom (paper III.A.2)"
  seed: 11
  trials: 500

tissue:
  mesh:
    source: liver_phantom         # or source: gmsh, file: my_abdomen.msh, with the same group names
    mesh_size: 24 mm              # ~500 liver surface triangles (paper IV.D: 498)
    skin_mesh_size: 10 mm
    volume: liver                 # body 0: the 3D physical group "liver"
  material:
    young_modulus: 8 kPa          # paper IV.D
    poisson_ratio: 0.4
    density: 1060 kg/m^3
  clamp: diaphragm                # the diaphragm-side surface, driven by respiration
  motion:
    waveform: lujan               # z(t) = z0 - b cos^2n(pi t / tau - phi), REFERENCES.md
    axis_amplitudes: [1.3 mm, -11.9 mm, 3.8 mm]   # peak to peak, inhale: inferior and anterior
    period: 4 s
    lujan_exponent: 2
    phase: 0 rad                  # t = 0 at the end of exhale: the tissue starts at rest
  skin:
    volume: skin                  # body 1: the 3D physical group "skin" (the abdominal wall)
    clamp: skin_rim               # held at its four edges
    motion_gain: [1, 1, 0.5]      # the wall moves with the liver, anterior-posterior at half its
                                  # amplitude. Measured (iso-constraint, 4 trials): a wall that does
                                  # not follow the liver's 11.9 mm superior-inferior slide
                                  # ([0, 0, 0.5]) ends 6.0 mm off (34 trials; 12 mm mesh: 1.8 mm),
                                  # this one 0.68 mm: the liver then shears the needle at the wall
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
  sampling: region_grid           # 500 pseudo-tumours on a lattice around the intended tumour
  grid_u: 10                      # 10 x 10 x 10 lattice over the ball's cube: 552 points in the ball
  centre: [-30 mm, -5 mm, 0 mm]   # the evaluation ball's centre
  radius: 20 mm                   # a little wider than the evaluation's 15 mm
  max_angle: 20 deg
  boundary_margin: 5 mm

simulation:
  dt: 20 ms                       # 50 Hz control period

insertion:
  constraint_spacing: 10 mm
  friction: viscous               # axial shaft friction proportional to inserted length and sliding
  viscous_friction: 1000 N s/m^2  # speed: 0.1 N at 5 cm and 2 mm/s (Barnett 2015's friction share).
                                  # Measured (iso-constraint, 2 trials, no respiration): with coulomb
                                  # (mu 0.3 or 0.1) the needle stops cutting 10 mm inside the liver,
                                  # the push grows to 5 N and a liver element inverts; viscous: done

robot:
  kind: ur3e                      # Cartesian motion controller dynamics, 20 ms latency, +-0.03 mm
  max_linear_speed: 25 mm/s       # the liver moves at up to ~15 mm/s (11.9 mm in 2 s, cos^4)
  max_angular_speed: 0.2 rad/s
  ur3e:
    latency: 20 ms                # the robot layer's defaults, stated
    repeatability: 0.03 mm
    controller_rate: 500 Hz

controller:
  kind: obj-constraint            # the expert (paper III.A.2 used iso-constraint: see the top)
  weights:
    position: 1
    theta1: 0.02
    theta2: 0.005
    rcm: 0.1
    rcm_radius: 1 mm
  look_ahead: 20 mm

variants:
  - name: expert                  # the study's controller

record:
  every: 25                       # the time series every 0.5 s (the samples hold every step)
  shape_every: 0

dataset:
  record: true                    # one learning sample per control step (table sample)
  every: 1
