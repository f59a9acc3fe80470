# The stress experiment (docs/experiments.md, "The stress experiment"): 100
# generated scenes of broad shapes for the lift trial to survive: YCB meshes
# from the real-data folder, and generated parts that are concave (L-brackets,
# shattered cylinders), hollow (tubes, hollow shattered cylinders, bottles),
# thin (plates, discs, flat blobs, 1-2 mm walls: thin_fraction) and tiny
# (scaled down to 0.4 x: scale); single objects and piles, some bagged; the
# three shipped grippers. Its seed and generation indices are disjoint from
# calibration.yaml's.
#   graspcell experiment scenes/experiments/stress.yaml --out out/stress --jobs 2
# Meshes come from ${GRASPCELL_REAL_DATA} (default ../shared/data beside the
# repository), or --mesh-dir DIR.
name: stress
seed: 2024
generated:
  seeds: [1000, 1099]        # generation indices
  objects: [1, 4]
  pile_fraction: 0.4
  bagged_fraction: 0.1
  kinds: []                  # all generator kinds
  mesh_dirs: ["${GRASPCELL_REAL_DATA:-../../../shared/data}/ycb"]
  mesh_fraction: 0.3
  scale: [0.4, 1.2]          # tiny parts: lengths x 0.4 .. x 1.2
  thin_fraction: 0.3         # plates, discs, flat blobs, thin brackets and walls
grippers:
  - ../../grippers/two_one_flat.yaml
  - ../../grippers/two_one_grooved.yaml
  - ../../grippers/two_one_padded.yaml
weights: ../config/weights.yaml
protocol: ../config/lift_protocol.yaml
execute: {top: 5, sample: 5, include_eliminated: true}
