# A tiny experiment for tests and smoke runs: the demo scene and two
# generated ones, two top candidates and two sampled ones each.
# Format: docs/experiments.md.
name: smoke
seed: 11
scenes: [../demo.yaml]
generated:
  count: 2                 # scenes gen-000000, gen-000001
  objects: [1, 2]          # drawn per scene
  pile_fraction: 0.5
  kinds: [box, cylinder, l_bracket]
grippers: [../../grippers/two_one_flat.yaml]
execute: {top: 2, sample: 2}
