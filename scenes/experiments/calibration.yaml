# The calibration experiment (docs/experiments.md, docs/calibration.md):
# 200 generated scenes, single objects and piles, some bagged, every
# generator kind, and YCB meshes from the real-data folder; 5 best and 5
# stratified-sampled candidates of each scene executed, eliminated ones
# included in the sample so the fit sees bad grasps as well as good ones.
#   graspcell experiment scenes/experiments/calibration.yaml --out out/calibration --jobs 2
# Meshes come from ${GRASPCELL_REAL_DATA} (default ../shared/data beside the
# repository), or --mesh-dir DIR.
name: calibration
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
grippers:
  - ../../grippers/two_one_flat.yaml
  - ../../grippers/two_one_grooved.yaml
  - ../../grippers/two_one_padded.yaml
weights: ../config/weights.yaml
protocol: ../config/lift_protocol.yaml
execute: {top: 5, sample: 5, include_eliminated: true}
