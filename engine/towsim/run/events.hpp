// What happens in a run besides its samples: the turn state of the guidance (or of the prescribed tow
// point), the power limit, waypoint crossings and the end of the run, each an event with its time; and the
// phase of every output sample (model/guidance.hpp: level, turn, transition).
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "towsim/model/model.hpp"

namespace towsim {

struct Event {
  double time = 0.0;   ///< [s]
  std::string kind;    ///< unstable_mode (at t = 0), waypoint, turn_start, turn_end, power_limited, power_restored, lost_control, diverged
  std::string detail;  ///< e.g. "waypoint 3", "turn 2"
};

struct TurnState {
  bool turning = false;
  int turn_id = 0;  ///< the guidance's own turn number where it has one (waypoint tags), else 0
};

/// Whether the tow vehicle's guidance (or the prescribed tow point) turns at (t, x).
TurnState turn_state(const Model& m, double t, const Eigen::Ref<const Eigen::VectorXd>& x);

/// Whether the tow vehicle's engine is power limited at x (false without a tow vehicle).
bool power_limited(const Model& m, const Eigen::Ref<const Eigen::VectorXd>& x);

/// The longest error-controlled step from (t, x) that does not fly past a discrete change of the tow
/// vehicle's guidance: its active waypoint (waypoint_step_bound) or the end of heading mode's one turn
/// (turn_end_step_bound). Infinite without either.
double guidance_step_bound(const Model& m, double t, const Eigen::Ref<const Eigen::VectorXd>& x);

/// Follows a run step by step: applies the waypoint switching rule to x after each accepted step and
/// records the events.
class StepObserver {
 public:
  StepObserver(const Model& m, double t0, const Eigen::Ref<const Eigen::VectorXd>& x0);
  /// After an accepted step to (t, x). Returns true when the guidance changed discretely in or at the end
  /// of the step, so that f jumped there: the active waypoint advanced (in x), or the one-turn maneuver
  /// of heading mode ended.
  bool after_step(double t, Eigen::Ref<Eigen::VectorXd> x);
  void finish(double t, const std::string& status, const std::string& reason);
  std::vector<Event> events;

 private:
  void observe(double t, const Eigen::Ref<const Eigen::VectorXd>& x);
  const Model& m_;
  bool turning_ = false, limited_ = false;
  int turn_id_ = 0, turns_ = 0;
};

/// Turns a sequence of samples' turn states into phases: turn while turning, transition for
/// phases.settle after a turn ends, level otherwise; turns numbered 1, 2, ... in order.
class PhaseTracker {
 public:
  explicit PhaseTracker(const Phases& p) : p_(p) {}
  Phase phase(double t, const TurnState& s);
  int turn_number() const { return turns_; }

 private:
  Phases p_;
  bool turning_ = false;
  int last_id_ = 0, turns_ = 0;
  double turn_end_ = -1.0;
};

}  // namespace towsim
