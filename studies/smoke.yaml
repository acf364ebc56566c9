# Smoke study: a few short insertions on a coarse gel, for a quick look (seconds, not hours)
# and for the CLI tests.
#
#   needlesteer study studies/smoke.yaml --db /tmp/smoke.sqlite
#   needlesteer results /tmp/smoke.sqlite

study:
  description: "3 short open-loop insertions on a coarse gel"
  seed: 1
  trials: 3

tissue:
  mesh:
    size: [6 cm, 4 cm, 4 cm]
    origin: [0, -2 cm, -2 cm]
    cells_x: 3                    # 3 x 2 x 2 cells x 6 = 72 tetrahedra
    cells_y: 2
    cells_z: 2
  material:
    young_modulus: 15 kPa

needle:
  length: 8 cm
  nodes: 7

start:
  tip_offset: 1 mm

trajectory:
  length: 2 cm                    # 10 s of insertion at 2 mm/s
  target_speed: 2 mm/s

controller:
  kind: open-loop

record:
  every: 5                        # every 100 ms
  shape_every: 0                  # no needle shapes
