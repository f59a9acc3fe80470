# The demo workcell with both objects in plastic bags (docs/formats.md, "bag"):
# a box and a cylinder on a 0.6 m square platform, seen
# straight down by a 640 x 480 stereo rig 0.75 m above. Format: docs/formats.md.
name: demo_bagged
seed: 1

platform:
  size: [0.6, 0.6]        # m, along x_W, y_W
  thickness: 0.02         # m
  friction: 0.6
  texture: {colour: [0.35, 0.35, 0.38], contrast: 0.7, feature_size: 0.004}

camera:
  width: 640              # px
  height: 480             # px
  focal_length: 600       # px
  baseline: 0.06          # m, right camera along +x of the left one
  near: 0.05              # m
  far: 3.0                # m
  pose:                   # X_WL, left camera, OpenCV frame
    position: [0, 0, 0.75]
    quaternion: [1, 0, 0, 0]   # [x, y, z, w]: x_C = +x_W, y_C = -y_W, z_C = -z_W (looking down)

sensor:
  num_disparities: 64     # px, multiple of 16
  min_disparity: 16       # px
  noise_stddev: 2         # grey levels

objects:
  - name: box
    shape: {type: box, size: [0.06, 0.04, 0.05]}   # m
    pose: {position: [-0.1, 0.05, 0.03]}
    mass: 0.2             # kg
    friction: 0.6
    texture: {colour: [0.8, 0.45, 0.2], contrast: 0.6, feature_size: 0.003}
    bag: {}               # defaults: clearance 6 mm, wrinkle 3 mm, 5 g, friction 0.3
  - name: cylinder
    shape: {type: cylinder, radius: 0.03, height: 0.08}   # m
    pose: {position: [0.1, -0.05, 0.045]}
    mass: 0.25            # kg
    friction: 0.6
    texture: {colour: [0.25, 0.5, 0.8], contrast: 0.6, feature_size: 0.005}
    bag: {clearance: 0.008, wrinkle: 0.004, friction: 0.2, seed: 3}

grippers: [../../grippers/two_one_flat.yaml]
