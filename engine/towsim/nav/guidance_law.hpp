// The guidance laws of the tow vehicle (model/guidance.hpp): the rate of the heading command, whether the
// vehicle is turning and in which turn, the rudder override of rudder mode, and the waypoint switching rule.
// The guidance state in x (state_layout.hpp): heading command psi_c [rad], heading turned so far in the
// one-turn maneuver [rad], the active waypoint k (the line from waypoint k - 1 to k), whether the one turn
// has ended (0, 1). The last two are piecewise constant and advanced by the run loop between steps, so that
// f never jumps inside a step: an implicit stage that straddled the turn's end would have no solution
// (the turned angle's rate is U / R below the turn's angle and zero above it).
#pragma once
#include <Eigen/Core>

#include "towsim/model/guidance.hpp"

namespace towsim {

struct GuidanceInput {
  double t = 0.0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< vehicle origin, north and east [m]
  double heading = 0.0, yaw_rate = 0.0;               ///< [rad], [rad/s]
  double speed = 0.0;                                 ///< through the water [m/s]
};

struct GuidanceOutput {
  double psi_rate = 0.0;      ///< dpsi_c/dt [rad/s] (also the yaw loop's rate feed-forward)
  double turned_rate = 0.0;   ///< d(turned)/dt [rad/s]
  bool turning = false;
  int turn_id = 0;            ///< which turn (1, 2, ...) while turning
  bool rudder_override = false;
  double rudder = 0.0;        ///< rudder mode's command [rad]
  double cross_track = 0.0;   ///< waypoint mode: distance to starboard of the active line [m]
};

/// state: psi_c, turned, active waypoint, turn ended.
GuidanceOutput guidance_law(const Guidance& g, const GuidanceInput& in, const double* state);

/// Waypoint mode: the active waypoint after the vehicle at `position` has passed as many as it has (inside
/// the acceptance circle, or past the normal plane through the waypoint); k unchanged otherwise. k equal
/// to the waypoint count means the list is done (the last line's heading is held).
int next_waypoint(const Guidance& g, const Eigen::Vector2d& position, int k);

/// Waypoint mode: the longest step [s] after which a vehicle at `position` moving at `speed` [m/s] has not
/// yet passed the active waypoint k by more than 5 % of its line: the time to its switching point (the
/// normal plane, or the acceptance circle), at least the time for 5 % of the line. The run loop advances k
/// between steps, so an error-controlled step longer than this would fly a stale line. Infinite when no
/// line is active.
double waypoint_step_bound(const Guidance& g, const Eigen::Vector2d& position, int k, double speed);

/// Heading mode's one-turn maneuver: the time [s] until the heading turned so far (`turned`) reaches the
/// turn's angle at the present rate speed / radius, a millionth more so that a step bounded by it ends just
/// past the turn's end rather than a sliver before it, and at least 1 ms. Infinite before the turn starts
/// (a schedule breakpoint), after it has ended, and for a turn without an end.
double turn_end_step_bound(const Guidance& g, double t, double turned, double speed);

/// Heading mode: whether the one turn has come to its end at (t, turned); the run loop then sets the
/// guidance state's turn-ended flag between steps.
bool turn_ended(const Guidance& g, double t, double turned);

/// Signed cross-track distance of p to starboard of the line a -> b, and the along-track distance from a.
Eigen::Vector2d line_coordinates(const Waypoint& a, const Waypoint& b, const Eigen::Vector2d& p);

}  // namespace towsim
