# A two-one interlocking gripper with V-grooved fingers: narrower, longer
# fingers and a smaller opening for small and round objects (the groove
# centres them: a lower angle_stddev penalty, docs/criteria.md). Frame G and
# the layout of every key: docs/formats.md (gripper file).
name: two_one_grooved
interface: grooved         # flat | grooved | padded
finger:
  width: 0.015             # m, along x_G
  thickness: 0.008         # m, along y_G
  length: 0.09             # m, along z_G
  spacing: 0.035           # m, centre-to-centre of the paired fingers along x_G (> 2 width)
opening:
  min: 0.0                 # m, between opposing pad faces
  max: 0.08                # m
finger_force: 20           # N, force limit of each finger drive
friction: 0.8              # Coulomb coefficient of the pads
finger_mass: 0.05          # kg per finger
palm_size: [0.06, 0.12, 0.03]   # m, palm box along x_G, y_G, z_G (x covers spacing + width = 0.05; y >= opening + 2 thickness = 0.096)
