# Mesh convergence of the gel insertion (the FE practitioner's first check): one insertion to a
# fixed target, open-loop and iso-constraint, on four resolutions of gel_straight's gel, from its
# 960 tets (19 mm elements) to 15000 (7.6 mm). What should converge: the tip's end position and
# the base force at 5 and 10 cm depth. Rigid lateral rows, Coulomb friction, and shaft points
# 19 mm apart on every mesh (one element of the coarsest), so that only the tissue mesh changes.
#
#   needlesteer study studies/convergence_gel.yaml            # -> results/convergence_gel.sqlite
#
# Numbers (not yet converged monotonically): docs/results/2026-12-22-coulomb-lock.md.

base: gel_straight.yaml

study:
  description: "Mesh convergence: one insertion, open-loop and iso-constraint, 960 to 15000 tets"
  trials: 1                       # one target (trial 0 of every variant: the same seed)

insertion:
  constraint_spacing: 19 mm       # the coarsest mesh's element size, on every mesh
  spacing_elements: 1

targets:
  max_angle: 10 deg               # trial 0: a target off the needle's axis, which iso-constraint steers to

record:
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
