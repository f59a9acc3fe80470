# The paper's two-one interlocking gripper with flat fingers. Frame G and the
# layout of every key: docs/formats.md (gripper file).
name: two_one_flat
interface: flat            # flat | grooved | padded
finger:
  width: 0.02              # m, along x_G
  thickness: 0.008         # m, along y_G
  length: 0.07             # m, along z_G
  spacing: 0.05            # m, centre-to-centre of the paired fingers along x_G (> 2 width)
opening:
  min: 0.0                 # m, between opposing pad faces
  max: 0.10                # m
finger_force: 20           # N, force limit of each finger drive
friction: 0.8              # Coulomb coefficient of the pads
finger_mass: 0.05          # kg per finger
palm_size: [0.08, 0.14, 0.03]   # m, palm box along x_G, y_G, z_G (x covers the spread fingers: spacing + width = 0.07)
