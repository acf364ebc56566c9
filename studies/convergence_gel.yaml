# Mesh convergence of the gel insertion (the FE practitioner's first check, issue 28): one
# insertion to a fixed target (trial 0), open-loop and iso-constraint, on five resolutions of
# gel_straight's gel box, 960 to 25920 tets (elements of 18.9 to 6.3 mm). What it measures, per
# run: the tip position when the depth first reaches 5 cm and 10 cm, the base force there (mean
# |F| over the 5 s ending at that step, the last 10 mm of insertion), and the tip at the end.
# Rigid lateral rows, Coulomb friction, and shaft points 19 mm apart on every mesh (one element
# of the coarsest), so that only the tissue mesh changes.
#
#   needlesteer study studies/convergence_gel.yaml --threads 1  # -> results/convergence_gel.sqlite (minutes)
#   needlesteer figures results/convergence_gel.sqlite --only convergence   # error against element size
#   needlesteer verify --only convergence    # the same runs (this file is compiled in) as verify rows
#
# Self-contained (no base:): `verify` runs this very text, compiled into the program. Only the
# keys that differ from the defaults are written (`needlesteer validate` prints every one): the
# gel is the default box, gel_straight's (12 x 8 x 8 cm, 15 kPa, mirrored tets, clamped below),
# Coulomb shaft friction mu 0.3; the cells per variant below.
# Numbers, the observed orders and the tip's 1/h axial finding: docs/results/2026-12-22-mesh-convergence.md;
# the force's window and today's numbers: docs/results/2026-12-25-convergence-force-window.md.

study:
  name: convergence_gel
  description: "Mesh convergence: one insertion, open-loop and iso-constraint, 960 to 25920 tets"
  seed: 2024                      # gel_straight's: trial 0 is its trial 0, on a 10 deg cone
  trials: 1                       # one target (trial 0 of every variant: the same seed)

start:
  orientation: trajectory         # needle along the trajectory, as gel_straight
  tip_offset: 2 mm                # the tip starts just outside the gel

trajectory:
  length: 10.5 cm                 # so that both controllers pass 10 cm depth

targets:
  max_angle: 10 deg               # trial 0: a target off the needle's axis, which iso-constraint steers to

insertion:
  constraint_spacing: 19 mm       # the coarsest mesh's element size, on every mesh
  spacing_elements: 1             # and one element apart: 19 mm on every one of these meshes

controller:
  kind: iso-constraint

record:
  every: 1                        # every step: the force is averaged over the 250 steps before a depth
  shape_every: 0

variants:
  - sweep:
      name: "{c}-{m}"
      over:
        c: {open-loop: {controller: {kind: open-loop}}, iso: {controller: {kind: iso-constraint}}}
        m:
          "960": {tissue: {mesh: {cells_x: 10, cells_y: 4, cells_z: 4}}}
          "3240": {tissue: {mesh: {cells_x: 15, cells_y: 6, cells_z: 6}}}
          "7680": {tissue: {mesh: {cells_x: 20, cells_y: 8, cells_z: 8}}}
          "15000": {tissue: {mesh: {cells_x: 25, cells_y: 10, cells_z: 10}}}
          "25920": {tissue: {mesh: {cells_x: 30, cells_y: 12, cells_z: 12}}}
