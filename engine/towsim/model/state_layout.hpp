// The layout of the one coupled state vector x. Named ranges, in this order:
//
//   joints   : interior cable joints j = 1..N-1, then joint N if the end body is a point (sphere or
//              none): 6 per joint, position NED [m] then velocity NED [m/s].
//   towfish  : 13 if the end body is a towfish: origin position NED (3) [m], attitude quaternion
//              body->NED (w, x, y, z) (4), body velocity u, v, w (3) [m/s], body rates p, q, r (3) [rad/s].
//   actuators: per towfish surface (wing first, then fins): deflection [rad], rate [rad/s].
//   control  : towfish controller integrals of the error: depth [m s], pitch, roll, yaw [rad s].
//
// Joint 0 is the tow point (prescribed, not in x). A tow vehicle's block will go in front of `joints`.
#pragma once

namespace towsim {

struct StateLayout {
  int links = 0;             ///< N
  int joint_offset = 0;      ///< first joint block
  int free_joints = 0;       ///< joints held in x (N-1, or N with a point end body)
  int towfish_offset = -1;   ///< -1: no towfish
  int actuator_offset = 0;
  int surfaces = 0;
  int control_offset = 0;
  int size = 0;
  static constexpr int kTowfishSize = 13;
  static constexpr int kControlSize = 4;

  int joint(int j) const { return joint_offset + 6 * (j - 1); }  ///< offset of joint j (1-based)
  int actuator(int s) const { return actuator_offset + 2 * s; }
};

}  // namespace towsim
