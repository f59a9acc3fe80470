# A two-one interlocking gripper with padded (compliant) fingers: wider,
# shorter fingers, a wide opening and high-friction pads (the pad conforms:
# a lower clearance_deviation penalty, docs/criteria.md). Frame G and the
# layout of every key: docs/formats.md (gripper file).
name: two_one_padded
interface: padded          # flat | grooved | padded
finger:
  width: 0.03              # m, along x_G
  thickness: 0.012         # m, along y_G (pad included)
  length: 0.06             # m, along z_G
  spacing: 0.07            # m, centre-to-centre of the paired fingers along x_G (> 2 width)
opening:
  min: 0.0                 # m, between opposing pad faces
  max: 0.12                # m
finger_force: 20           # N, force limit of each finger drive
friction: 1.2              # Coulomb coefficient of the pads (rubber)
finger_mass: 0.06          # kg per finger
palm_size: [0.11, 0.16, 0.03]   # m, palm box along x_G, y_G, z_G (x covers spacing + width = 0.10; y >= opening + 2 thickness = 0.144)
