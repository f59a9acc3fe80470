# Speed and scaling figure (docs/experiments.md, "Speed"): 20 generated
# scenes of 1-3 objects, 10 executed candidates each (5 best + 5 sampled).
#   time graspcell experiment scenes/experiments/scaling.yaml --out /tmp/s1 --jobs 1 --no-timing
#   time graspcell experiment scenes/experiments/scaling.yaml --out /tmp/s2 --jobs 2 --no-timing
name: scaling
seed: 2026
generated:
  count: 20
  objects: [1, 3]
  pile_fraction: 0.3
  bagged_fraction: 0.1
grippers: [../../grippers/two_one_flat.yaml]
execute: {top: 5, sample: 5}
