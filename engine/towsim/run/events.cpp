#include "towsim/run/events.hpp"

#include <cmath>

#include "towsim/coupling/end.hpp"
#include "towsim/nav/guidance_law.hpp"
#include "towsim/physics/propulsion.hpp"
#include "towsim/physics/rigid_body.hpp"
#include "towsim/physics/tow_point.hpp"
#include "towsim/physics/vehicle_loads.hpp"

namespace towsim {

namespace {

constexpr double kTableTurnRate = 0.1 * 3.14159265358979323846 / 180.0;  // 0.1 deg/s of course change

TurnState tow_point_turn(const TowPointMotion& tow, double t) {
  TurnState s;
  switch (tow.kind) {
    case TowPointMotion::Kind::straight:
      break;
    case TowPointMotion::Kind::turn: {
      const double duration = tow.turn_angle > 0.0 ? tow.turn_angle * tow.turn_radius / tow.speed : INFINITY;
      s.turning = t >= tow.turn_start && t < tow.turn_start + duration;
      break;
    }
    case TowPointMotion::Kind::table: {
      const TowPointState p = tow_point(tow, t);
      const double v2 = p.v.head<2>().squaredNorm();
      const double rate = v2 > 1e-12 ? std::abs(p.v.x() * p.a.y() - p.v.y() * p.a.x()) / v2 : 0.0;
      s.turning = rate > kTableTurnRate;
      break;
    }
  }
  return s;
}

}  // namespace

TurnState turn_state(const Model& m, double t, const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (m.top.type == CableEnd::Type::prescribed) return tow_point_turn(m.tow, t);
  if (m.top.type != CableEnd::Type::vehicle) return {};
  const Vehicle& v = m.top.vehicle;
  const BodySlots& B = m.layout.top;
  const BodyPose p = body_pose(x, B.pose);
  const Vec6 nu_r = relative_velocity(m.env, p.R, p.nu);
  const GuidanceInput in{t, p.r_o.head<2>(), euler_zyx(p.R).z(), p.nu[5], nu_r.head<3>().norm()};
  const GuidanceOutput g = guidance_law(v.guidance, in, x.data() + B.guidance);
  return {g.turning, g.turn_id};
}

bool power_limited(const Model& m, const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (m.top.type != CableEnd::Type::vehicle) return false;
  const BodySlots& B = m.layout.top;
  const BodyPose p = body_pose(x, B.pose);
  const Vec6 nu_r = relative_velocity(m.env, p.R, p.nu);
  return propulsion(m.top.vehicle.propulsion, m.env.rho, x[B.engine], x[B.engine + 1], nu_r).limited;
}

double guidance_step_bound(const Model& m, double t, const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (m.top.type != CableEnd::Type::vehicle) return INFINITY;
  const Guidance& g = m.top.vehicle.guidance;
  const BodySlots& B = m.layout.top;
  if (g.mode == Guidance::Mode::waypoints)
    return waypoint_step_bound(g, x.segment<2>(B.pose), static_cast<int>(std::lround(x[B.guidance + 2])),
                               x[B.pose + 7]);
  if (g.mode != Guidance::Mode::heading || !g.turn || x[B.guidance + 3] >= 0.5) return INFINITY;
  const BodyPose p = body_pose(x, B.pose);
  return turn_end_step_bound(g, t, x[B.guidance + 1], relative_velocity(m.env, p.R, p.nu).head<3>().norm());
}

StepObserver::StepObserver(const Model& m, double t0, const Eigen::Ref<const Eigen::VectorXd>& x0) : m_(m) {
  observe(t0, x0);
}

void StepObserver::observe(double t, const Eigen::Ref<const Eigen::VectorXd>& x) {
  const TurnState s = turn_state(m_, t, x);
  const bool new_turn = s.turning && (!turning_ || s.turn_id != turn_id_);
  if (turning_ && (!s.turning || new_turn)) events.push_back({t, "turn_end", "turn " + std::to_string(turns_)});
  if (new_turn) events.push_back({t, "turn_start", "turn " + std::to_string(++turns_)});
  turning_ = s.turning;
  turn_id_ = s.turn_id;
  const bool limited = power_limited(m_, x);
  if (limited != limited_) events.push_back({t, limited ? "power_limited" : "power_restored", ""});
  limited_ = limited;
}

bool StepObserver::after_step(double t, Eigen::Ref<Eigen::VectorXd> x) {
  bool changed = false;
  if (m_.top.type == CableEnd::Type::vehicle && m_.top.vehicle.guidance.mode == Guidance::Mode::waypoints) {
    const int slot = m_.layout.top.guidance + 2;
    const int k = static_cast<int>(std::lround(x[slot]));
    const int next = next_waypoint(m_.top.vehicle.guidance, x.segment<2>(m_.layout.top.pose), k);
    for (int w = k; w < next; ++w) events.push_back({t, "waypoint", "waypoint " + std::to_string(w)});
    if (next != k) {
      x[slot] = next;
      changed = true;
    }
  }
  if (m_.top.type == CableEnd::Type::vehicle) {
    const int slot = m_.layout.top.guidance;
    if (x[slot + 3] < 0.5 && turn_ended(m_.top.vehicle.guidance, t, x[slot + 1])) {
      x[slot + 3] = 1.0;
      changed = true;
    }
  }
  observe(t, x);
  return changed;
}

void StepObserver::finish(double t, const std::string& status, const std::string& reason) {
  if (status != "ok") events.push_back({t, status, reason});
}

Phase PhaseTracker::phase(double t, const TurnState& s) {
  const bool new_turn = s.turning && (!turning_ || s.turn_id != last_id_);
  if (turning_ && !s.turning) turn_end_ = t;
  if (new_turn) ++turns_;
  turning_ = s.turning;
  last_id_ = s.turn_id;
  if (s.turning) return Phase::turn;
  return turn_end_ >= 0.0 && t - turn_end_ < p_.settle ? Phase::transition : Phase::level;
}

}  // namespace towsim
