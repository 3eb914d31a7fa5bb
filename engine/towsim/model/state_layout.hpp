// The layout of the one coupled state vector x: named slots, in this order.
//
//   top body      : the block of the top end if it is a 6-DOF body (the tow vehicle), see BodySlots
//   joints        : cable joints j = 1..N-1, then joint N if the bottom end is a point (sphere or free):
//                   6 per joint, position NED [m] then velocity NED [m/s]. Joint 0 belongs to the top end
//                   (prescribed point, anchor or body tow point) and is never in x.
//   bottom body   : the block of the bottom end if it is a 6-DOF body (the towfish), see BodySlots
//
// A body block (BodySlots), each slot -1 when the body has none:
//   pose       13: origin position NED (3) [m], attitude quaternion body->NED (w, x, y, z) (4),
//                  body velocity u, v, w (3) [m/s], body rates p, q, r (3) [rad/s]
//   actuators  2 per control surface: deflection [rad], rate [rad/s]
//   control    controller integrals of the error: towfish depth [m s], pitch, roll, yaw [rad s];
//              vehicle roll, pitch [rad s], depth [m s], yaw [rad s]
//   engine     2: propeller shaft speed [rev/s], governor integral of the rpm error [rpm s]
//   tanks      1 per ballast tank: water volume [m^3]
//   fuel       1: fuel-bag fill fraction [-]
//   guidance   4: heading command [rad], heading turned so far in the turn [rad], active waypoint k (the line
//              from waypoint k - 1 to k), heading mode's one turn ended (0 or 1); the last two piecewise
//              constant, advanced by the run loop between steps
#pragma once

namespace towsim {

struct BodySlots {
  int pose = -1, actuators = -1, surfaces = 0, control = -1, controls = 0;
  int engine = -1, tanks = -1, tank_count = 0, fuel = -1, guidance = -1;
  int begin = -1, end = -1;  ///< [begin, end) of the whole block
  static constexpr int kPoseSize = 13;
  int actuator(int s) const { return actuators + 2 * s; }
  bool present() const { return pose >= 0; }
};

struct StateLayout {
  int links = 0;             ///< N
  int joint_offset = 0;      ///< first joint block
  int free_joints = 0;       ///< joints held in x (N-1, or N with a point bottom end)
  BodySlots top, bottom;
  int size = 0;
  static constexpr int kTowfishControls = 4, kVehicleControls = 4, kEngineSize = 2, kGuidanceSize = 4;

  int joint(int j) const { return joint_offset + 6 * (j - 1); }  ///< offset of joint j (1-based)
};

}  // namespace towsim
