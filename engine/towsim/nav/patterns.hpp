// Generated maneuvers as waypoint lists (model/guidance.hpp), every waypoint tagged with the turn its line
// belongs to (0 on a straight leg):
//   figure8  the trials maneuver: a straight leg, a loop one way, a loop the other way (turns 1 and 2) and
//            the same leg again. Loops of a full circle meet at the leg's end; a loop of less (over 180 deg)
//            ends on a crossing leg, the circles' inner tangent, which crosses the leg's line halfway and
//            belongs half to each turn, and the second loop leaves on the leg's line
//   survey   preview mode's minehunting pattern (the paper's Fig. 2): parallel lanes of the swath length at
//            the lane spacing, flown in alternate directions from lane 0. Where adjacent lanes are closer
//            than the minimum turn diameter allows, the lanes are interleaved: the order has the fewest lane
//            changes narrower than a turn diameter, then the least transit (exact up to 12 lanes, greedy
//            beyond). A narrow change is a keyhole (omega) turn of three arcs. Every arc has the minimum
//            turn diameter; a lane change wider than it is two quarter circles and a straight between them.
// Waypoints lie at the given spacing along straight lines (the last gap of a line is its remainder) and at
// equal angles no more than the spacing apart along arcs.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "towsim/model/guidance.hpp"

namespace towsim {

struct Figure8 {
  double turn_diameter = 250.0;     ///< [m]
  double leg_length = 1000.0;       ///< straight leg before (and after) the turns [m]
  double heading = 0.0;             ///< of the leg [rad]
  double first_turn_sign = 1.0;     ///< +1: the first circle to starboard
  double loop_angle = 2.0 * 3.14159265358979323846;  ///< heading change of each loop, in (pi, 2 pi] [rad]
  double spacing = 10.0;            ///< waypoint spacing [m]
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
};

struct Survey {
  double lane_spacing = 100.0;      ///< between adjacent lanes' centre lines [m]
  double min_turn_diameter = 250.0; ///< [m]
  double swath_length = 2000.0;     ///< length of a lane [m]
  double speed = 5.0;               ///< nominal speed, for the waypoints' estimated times [m/s]
  double spacing = 50.0;            ///< waypoint spacing [m]
  int sweeps = 4;                   ///< number of lanes
  double heading = 0.0;             ///< of the first lane [rad]
  double side = 1.0;                ///< +1: the lanes step to starboard of the first
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
};

struct SurveyPattern {
  std::vector<Waypoint> waypoints;
  std::vector<int> lane_order;      ///< lanes in the order flown (lane 0 the first)
  std::vector<std::string> turn_kind;  ///< per lane change: "u-turn" or "keyhole"
};

/// Most waypoints a generated pattern may have; a finer spacing or a longer pattern is a std::length_error.
constexpr std::size_t kMaxWaypoints = 1000000;
/// Largest waypoint CSV file read (bytes), and the largest turn number in it.
constexpr std::uintmax_t kMaxWaypointFileBytes = 4 * 1024 * 1024;
constexpr int kMaxTurn = 1000000;

std::vector<Waypoint> figure8_waypoints(const Figure8& f);
SurveyPattern survey_pattern(const Survey& s);

/// CSV with a header: x_m,y_m,turn[,t_s]; t_s the time at the nominal speed (written when speed > 0).
void write_waypoints_csv(const std::string& path, const std::vector<Waypoint>& w, double speed);
/// Reads x_m,y_m[,turn] rows (a header line is skipped) from a regular file of at most kMaxWaypointFileBytes;
/// throws std::runtime_error naming file and line.
std::vector<Waypoint> read_waypoints_csv(const std::string& path);

}  // namespace towsim
