# The validation experiment (docs/calibration.md, "Validation"): the same
# settings as calibration.yaml on scenes it never saw, to report calibrated
# weights on. Disjoint from calibration in seeds (master seed 2718, not 1995;
# generation indices 1000-1199, not 0-199) and in objects: all seven
# generator kinds, so l_bracket and bottle are drawn only here, and only the
# four YCB meshes calibration never draws (YcbFoamBrick, YcbMustardBottle,
# YcbPottedMeatCan, YcbTomatoSoupCan). No scene files: calibration's
# scenes/demo.yaml stays on the calibration side.
# Report on it only: never tune the calibration (weights, kinds, meshes,
# calibration.yaml) on this experiment's results.
#   graspcell experiment scenes/experiments/validation.yaml --out out/validation --jobs 2
# Meshes come from ${GRASPCELL_REAL_DATA} (default ../shared/data beside the
# repository), or --mesh-dir DIR (mesh_names still apply to it).
name: validation
seed: 2718
generated:
  seeds: [1000, 1199]        # generation indices, disjoint from calibration's [0, 199]
  objects: [1, 4]
  pile_fraction: 0.4
  bagged_fraction: 0.2
  kinds: []                  # all generator kinds, l_bracket and bottle included
  mesh_dirs: ["${GRASPCELL_REAL_DATA:-../../../shared/data}/ycb"]
  mesh_names: [YcbFoamBrick, YcbMustardBottle, YcbPottedMeatCan, YcbTomatoSoupCan]
  mesh_fraction: 0.3
grippers:
  - ../../grippers/two_one_flat.yaml
  - ../../grippers/two_one_grooved.yaml
  - ../../grippers/two_one_padded.yaml
weights: ../config/weights.yaml
protocol: ../config/lift_protocol.yaml
execute: {top: 5, sample: 5, include_eliminated: true}
