// Navigation of the tow vehicle (the paper's three modes, plus generated maneuvers):
//   heading    hold a heading set point, or a time table of them, through a rate-limited heading command
//              (a big change becomes a steady turn); optionally one steady turn of a given diameter
//   rudder     time-tagged rudder commands (flying from a console); roll, pitch and depth stay automatic
//   waypoints  follow the lines through inertial waypoints by line of sight with a lookahead, switching at
//              an acceptance circle or on passing the waypoint's normal plane. Figure-8 trials maneuvers and
//              preview-mode survey patterns (nav/patterns.hpp) are waypoint lists, each waypoint tagged with
//              the turn it ends (0 on a straight leg), so the phases come from the guidance itself.
#pragma once
#include <string>
#include <vector>

namespace towsim {

struct Waypoint {
  double x = 0.0, y = 0.0;  ///< NED north, east [m]
  int turn = 0;             ///< the segment that ends here: 0 a straight leg, k > 0 on the k-th turn
};

struct HeadingStep {
  double time = 0.0;     ///< from this time on [s]
  double heading = 0.0;  ///< set point [rad]
};

struct RudderCommand {
  double time = 0.0;   ///< [s]
  double angle = 0.0;  ///< [rad]
};

struct Guidance {
  enum class Mode { heading, rudder, waypoints } mode = Mode::heading;
  double heading = 0.0;               ///< initial heading, and the set point without a schedule [rad]
  // Heading command psi_c: dpsi_c/dt = clamp(gain * (psi_target - psi_c), +-rate limit), the rate limit
  // max_turn_rate or U / min_turn_radius (U the speed through water); neither: no limit.
  double heading_gain = 0.5;          ///< [1/s]
  double max_turn_rate = 0.0;         ///< [rad/s], 0: none
  double min_turn_radius = 0.0;       ///< [m], 0: none
  std::vector<HeadingStep> schedule;  ///< heading mode: set points from their times on
  // Heading mode: one steady turn, dpsi_c/dt = +-U / R from turn_start for turn_angle (0: keep turning).
  bool turn = false;
  double turn_start = 0.0;    ///< [s]
  double turn_radius = 0.0;   ///< [m]
  double turn_sign = 1.0;     ///< +1 starboard
  double turn_angle = 0.0;    ///< [rad]
  // Rudder mode: the command of every rudder surface is the table's value (held from one time to the next,
  // or linear between them).
  std::vector<RudderCommand> rudder;
  bool rudder_linear = false;
  std::vector<int> rudder_surfaces;  ///< surfaces whose allocation is yaw alone
  // Waypoint mode.
  std::vector<Waypoint> waypoints;   ///< the first is the start of the first line
  double lookahead = 50.0;           ///< line-of-sight lookahead distance [m]
  double acceptance_radius = 0.0;    ///< switch inside this circle [m]; the normal plane always switches
  std::string pattern = "none";      ///< where the waypoints came from: list, file, figure8, survey
  double pattern_speed = 0.0;        ///< survey: the nominal speed [m/s]
  std::vector<int> lane_order;       ///< survey: lanes in the order flown
  std::vector<std::string> lane_turns;  ///< survey: each lane change, "u-turn" or "keyhole"
};

/// How a run's samples are put in phases: turn while the guidance turns (or the prescribed tow point does),
/// transition for `settle` after each turn, level otherwise. Level-flight values are means over the
/// `level_window` before the first turn (the end of the run without one), turn values extrema over the
/// turn and transition samples. 90 s covers the towed system's overshoot after a turn: in the default run
/// (250 m of cable at 5 m/s) the tension peaks 40 s after the turn's end and the towfish's depth 60 s after.
struct Phases {
  double settle = 90.0;        ///< [s]
  double level_window = 10.0;  ///< [s]
};

enum class Phase { level = 0, turn = 1, transition = 2 };

}  // namespace towsim
