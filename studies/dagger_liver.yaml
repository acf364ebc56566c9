# Expert relabelling (DAgger) for the liver's rfcn: the rfcn drives the insertions under
# respiration, through the wall, with the UR3e, and at every control step obj-constraint, the
# expert of studies/dataset_liver.yaml, is asked what it would command in the state the rfcn
# reached (its answer is the label; the rfcn's own command is kept in sample.exec_*). Targets are
# random in the dataset's 20 mm ball with the round's own seed, never the evaluation tumours of
# studies/liver_respiration.yaml (seed 2025). studies/dagger.sh liver runs the rounds:
#
#   needlesteer study studies/dagger_liver.yaml --db results/dagger_liver_1.sqlite \
#       --set controller.model=../results/liver_rfcn_bc.nsmodel --set study.seed=201
#
# Everything else is studies/dataset_liver.yaml's.

study:
  description: "Expert relabelling: liver rfcn insertions labelled by obj-constraint (respiration, UR3e)"
  seed: 201                       # a round's own tumours (studies/dagger.sh: 200 + round)
  trials: 100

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
  sampling: region                # random in the ball, the round's own seed (study.seed)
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
  kind: rfcn                      # the learner drives (the model of the previous round)
  model: ../models/liver_rfcn.nsmodel
  weights:
    position: 1
    theta1: 0.02
    theta2: 0.005
    rcm: 0.1
    rcm_radius: 1 mm
  look_ahead: 20 mm

variants:
  - name: relabelled              # the rfcn drives, obj-constraint labels

record:
  every: 25                       # the time series every 0.5 s (the samples hold every step)
  shape_every: 0

dataset:
  record: true                    # one learning sample per control step (table sample)
  every: 1
  label_with: obj-constraint      # the expert of studies/dataset_liver.yaml labels, the rfcn drives
