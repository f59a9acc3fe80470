# The calibration experiment with active stereo (docs/calibration.md,
# "Measured"): scenes/experiments/calibration.yaml with every generated scene
# lit by the dot projector (docs/render.md, "Projector"); the same seeds,
# objects and candidates otherwise.
#   graspcell experiment scenes/experiments/calibration_active.yaml --out out/calibration_active --jobs 2
name: calibration_active
seed: 1995
scenes:
  - ../demo.yaml
generated:
  seeds: [0, 199]            # generation indices; extend with [200, 399] for more, disjoint scenes
  objects: [1, 4]
  pile_fraction: 0.4
  bagged_fraction: 0.2
  kinds: []                  # all generator kinds
  mesh_dirs: ["${GRASPCELL_REAL_DATA:-../../../shared/data}/ycb"]
  mesh_fraction: 0.3
  projector: true           # active stereo in every generated scene
grippers:
  - ../../grippers/two_one_flat.yaml
  - ../../grippers/two_one_grooved.yaml
  - ../../grippers/two_one_padded.yaml
weights: ../config/weights.yaml
protocol: ../config/lift_protocol.yaml
execute: {top: 5, sample: 5, include_eliminated: true}
