# The calibration experiment (docs/experiments.md, docs/calibration.md):
# 200 generated scenes, single objects and piles, some bagged, five of the
# seven generator kinds, and five of the nine YCB meshes of the real-data
# folder; 5 best and 5 stratified-sampled candidates of each scene executed,
# eliminated ones included in the sample so the fit sees bad grasps as well
# as good ones.
# Held out for validation.yaml (never drawn here): the kinds l_bracket and
# bottle, the meshes YcbFoamBrick, YcbMustardBottle, YcbPottedMeatCan and
# YcbTomatoSoupCan, and validation's master seed and generation indices.
# Fit the weights on this experiment's results only; never tune anything
# (weights, kinds, meshes, this file) on validation's results.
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
  kinds: [box, cylinder, shattered_cylinder, blob, tube]   # l_bracket, bottle held out
  mesh_dirs: ["${GRASPCELL_REAL_DATA:-../../../shared/data}/ycb"]
  mesh_names: [YcbBanana, YcbGelatinBox, YcbMasterChefCan, YcbPowerDrill, YcbScissors]
  mesh_fraction: 0.3
grippers:
  - ../../grippers/two_one_flat.yaml
  - ../../grippers/two_one_grooved.yaml
  - ../../grippers/two_one_padded.yaml
weights: ../config/weights.yaml
protocol: ../config/lift_protocol.yaml
execute: {top: 5, sample: 5, include_eliminated: true}
