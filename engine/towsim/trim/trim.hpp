// Initial states. trim() computes the steady straight tow directly: everything moves at the tow velocity,
// the towfish holds its pitch set point with roll zero and its nose into the relative flow, and the
// autopilot's wing and pitch-fin commands are found so that (a) the towfish's pitch moment about its tow
// point vanishes and (b) its depth equals the depth set point. For each candidate, the discrete cable
// (the same lumped links as the dynamics) is marched up from the end body: link k's direction solves
//   T_k e_k = T_{k+1} e_{k+1} + 1/2 f_{k+1}(e_{k+1}) L_{k+1} + 1/2 f_k(e_k) L_k,
// so the result is an exact equilibrium of the dynamic model, not of the continuous cable.
// When the depth set point lies outside what the wing can reach, TrimError says so with the range.
#pragma once
#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

#include "towsim/model/model.hpp"

namespace towsim {

class TrimError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The tow vehicle in steady straight flight at its rpm set point (or as fast as its engine allows).
struct VehicleTrim {
  bool present = false;
  double speed = 0.0;              ///< through the water [m/s]
  double depth = 0.0, pitch = 0.0;  ///< [m], [rad]
  double engine_rpm = 0.0, rack = 0.0, power = 0.0, thrust = 0.0;  ///< [rpm], [-], [W], [N]
  bool power_limited = false;
  double tow_tension = 0.0;        ///< at the vehicle's tow point [N]
  std::vector<double> channels;    ///< roll, pitch, depth, yaw commands [rad]
  std::vector<double> deflections;  ///< per surface [rad]
};

struct SteadyState {
  Eigen::VectorXd x;
  double tension_top = 0.0, tension_bottom = 0.0;  ///< [N]
  double depth = 0.0;                              ///< end body depth (towfish origin) [m]
  double layback = 0.0;                            ///< horizontal tow point -> cable end [m]
  double top_angle = 0.0;                          ///< tow force below the horizontal [rad]
  double pitch = 0.0;                              ///< towfish pitch [rad]
  double wing = 0.0, pitch_command = 0.0;          ///< [rad]
  std::vector<double> deflections;                 ///< per towfish surface [rad]
  std::vector<double> link_tension;                ///< [N]
  Eigen::Vector3d top_force_n = Eigen::Vector3d::Zero();  ///< the cable's force on the top end [N]
  VehicleTrim vehicle;                             ///< the tow vehicle's trim (vehicle top end only)
  std::string warning;                             ///< e.g. an autopilot that cannot hold the trim
  /// The part of `warning` that says a set point is not reached although its loop has integral action (a
  /// towfish short of its depth with its wing's integral at its limit): what a run or a study case reports.
  std::string shortfall;
  /// With TrimOptions::nearest_depth: why the towfish's depth set point is out of reach (empty if not).
  std::string unreachable;
};

struct TrimOptions {
  /// A depth set point out of the wing's reach gives the trim at the nearest reachable depth (wing at its
  /// limit) with SteadyState::unreachable set, not a TrimError: the tow vehicle's trim needs the cable's
  /// load at speeds its iterations pass through, and judges reach at the speed it converges to.
  bool nearest_depth = false;
};

SteadyState trim(const Model& model, const TrimOptions& options = {});

/// The coupled trim with the tow vehicle at the top end (vehicle_trim.cpp): the cable and towfish trimmed
/// as behind a prescribed point moving at the vehicle's speed, then the vehicle's speed, plane commands
/// and shaft speed solved so that its surge, heave, pitch and shaft accelerations vanish in calc_derivative
/// itself. An rpm set point beyond the engine's power gives the power-limited trim (rack at 1).
SteadyState trim_with_vehicle(const Model& model);

/// The state at t = 0 chosen by model.initial (trim, straight line, or arc); from a trim, its shortfall
/// (SteadyState::shortfall: a set point not reached) into `trim_shortfall` when given.
Eigen::VectorXd initial_state(const Model& model, std::string* trim_shortfall = nullptr);

}  // namespace towsim
