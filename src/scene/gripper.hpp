#pragma once
/// A two-one interlocking gripper (the paper's): three parallel flat fingers,
/// one on one side and two on the other, interlacing when closed.
///
/// Gripper frame G (docs/grippers.md): origin at the centre between the finger
/// pads; +z_G the approach direction (palm towards finger tips); +y_G the
/// closing direction of the single finger (single finger on -y, the pair on
/// +y); x_G = y_G × z_G, along the finger width (the pair is split along x).
/// Fingers span z_G in [-finger_length/2, +finger_length/2]; the palm lies
/// behind them, z_G < -finger_length/2.
#include <string>
#include <vector>

#include "geometry/geometry.hpp"

namespace graspcell {

/// Finger interface type.
enum class FingerInterface { Flat, Grooved, Padded };

/// A gripper file, validated.
struct GripperSpec {
  std::string name;
  FingerInterface interface = FingerInterface::Flat;
  double finger_width = 0.02;      ///< along x_G (m)
  double finger_thickness = 0.008; ///< along y_G (m)
  double finger_length = 0.07;     ///< along z_G (m)
  double finger_spacing = 0.05;    ///< centre-to-centre distance of the paired fingers along x_G (m), > 2 finger_width
  double opening_min = 0.0;        ///< smallest distance between opposing pad faces (m)
  double opening_max = 0.10;       ///< widest distance between opposing pad faces (m)
  double finger_force = 20.0;      ///< force limit of each finger's drive (N)
  double friction = 0.8;           ///< Coulomb coefficient of the pads
  double finger_mass = 0.05;       ///< kg per finger
  Eigen::Vector3d palm_size{0.12, 0.14, 0.03}; ///< palm box extents along x_G, y_G, z_G (m)
};

/// Which part of the gripper a box is.
enum class GripperPart { Palm, SingleFinger, PairFinger };

/// One box of the gripper's collision geometry, in frame G.
struct GripperBox {
  GripperPart part;
  OrientedBox box;  ///< X_WB here is X_GB (pose in the gripper frame)
};

/// The gripper's geometry at a given opening (distance between opposing pad
/// faces, m), in frame G: palm, single finger, two paired fingers.
std::vector<GripperBox> gripper_boxes(const GripperSpec& gripper, double opening);

}  // namespace graspcell
