#include "towsim/nav/guidance_law.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace towsim {

namespace {

constexpr double kTwoPi = 6.28318530717958647692;
constexpr double kTurningError = 0.0174532925199432958;  // 1 deg: the heading command still moving

double rate_limit(const Guidance& g, double speed) {
  if (g.max_turn_rate > 0.0) return g.max_turn_rate;
  if (g.min_turn_radius > 0.0) return speed / g.min_turn_radius;
  return 0.0;
}

double track(const Guidance& g, double target, double psi_c, double speed, GuidanceOutput& out,
             double feed_forward = 0.0) {
  const double err = std::remainder(target - psi_c, kTwoPi);
  const double limit = rate_limit(g, speed);
  double rate = feed_forward + g.heading_gain * err;
  if (limit > 0.0) rate = std::clamp(rate, -limit, limit);
  out.turning = std::abs(err) > kTurningError;
  return rate;
}

double rudder_at(const Guidance& g, double t) {
  const auto& c = g.rudder;
  if (c.empty() || t < c.front().time) return 0.0;
  std::size_t i = std::upper_bound(c.begin(), c.end(), t, [](double v, const RudderCommand& r) { return v < r.time; }) -
                  c.begin() - 1;
  if (!g.rudder_linear || i + 1 >= c.size()) return c[i].angle;
  const double f = (t - c[i].time) / (c[i + 1].time - c[i].time);
  return c[i].angle + f * (c[i + 1].angle - c[i].angle);
}

}  // namespace

Eigen::Vector2d line_coordinates(const Waypoint& a, const Waypoint& b, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d(b.x - a.x, b.y - a.y);
  const double L = d.norm();
  const Eigen::Vector2d u = L > 0.0 ? Eigen::Vector2d(d / L) : Eigen::Vector2d(1.0, 0.0);
  const Eigen::Vector2d r = p - Eigen::Vector2d(a.x, a.y);
  return {-u.y() * r.x() + u.x() * r.y(), u.dot(r)};  // starboard of a north-east line: (-sin, cos)
}

GuidanceOutput guidance_law(const Guidance& g, const GuidanceInput& in, const double* state) {
  GuidanceOutput out;
  const double psi_c = state[0];
  switch (g.mode) {
    case Guidance::Mode::rudder:
      out.rudder_override = true;
      out.rudder = rudder_at(g, in.t);
      out.psi_rate = in.yaw_rate;  // the command follows the heading; the yaw loop is not used
      out.turning = std::abs(out.rudder) > kTurningError;
      out.turn_id = out.turning ? 1 : 0;
      break;
    case Guidance::Mode::heading:
      if (g.turn && in.t >= g.turn_start && state[3] < 0.5) {
        out.psi_rate = g.turn_sign * in.speed / g.turn_radius;
        out.turned_rate = std::abs(out.psi_rate);
        out.turning = true;
        out.turn_id = 1;
      } else if (!g.turn) {
        double target = g.heading;
        int step = 0;
        for (std::size_t i = 0; i < g.schedule.size(); ++i)
          if (in.t >= g.schedule[i].time) {
            target = g.schedule[i].heading;
            step = static_cast<int>(i) + 1;
          }
        out.psi_rate = track(g, target, psi_c, in.speed, out);
        out.turn_id = out.turning ? std::max(step, 1) : 0;
      }
      break;
    case Guidance::Mode::waypoints: {
      const int n = static_cast<int>(g.waypoints.size());
      const int k = std::clamp(static_cast<int>(std::lround(state[2])), 1, n);
      const Waypoint& a = g.waypoints[(k < n ? k : n - 1) - 1];
      const Waypoint& b = g.waypoints[k < n ? k : n - 1];
      double alpha = std::atan2(b.y - a.y, b.x - a.x);
      double target = alpha, feed_forward = 0.0;
      if (k < n) {
        const Eigen::Vector2d lc = line_coordinates(a, b, in.position);
        out.cross_track = lc.x();
        // On a turn's arc of waypoints: the arc's own heading, which turns from alpha - turn/2 to
        // alpha + turn/2 along each chord (turn: the heading change to the next line), so the target does
        // not jump at every waypoint; and the arc's turn rate U kappa as a feed-forward.
        if (b.turn > 0 && k + 1 < n && g.waypoints[k + 1].turn == b.turn) {
          const Waypoint& c = g.waypoints[k + 1];
          const double turn = std::remainder(std::atan2(c.y - b.y, c.x - b.x) - alpha, kTwoPi);
          const double L = std::hypot(b.x - a.x, b.y - a.y);
          alpha += turn * (std::clamp(lc.y() / L, 0.0, 1.0) - 0.5);
          feed_forward = in.speed * turn / L;
        }
        target = alpha - std::atan2(out.cross_track, g.lookahead);
      }
      out.psi_rate = track(g, target, psi_c, in.speed, out, feed_forward);
      out.turn_id = k < n ? b.turn : 0;
      out.turning = out.turn_id > 0;
      break;
    }
  }
  return out;
}

double waypoint_step_bound(const Guidance& g, const Eigen::Vector2d& p, int k, double speed) {
  const int n = static_cast<int>(g.waypoints.size());
  if (k < 1 || k >= n) return std::numeric_limits<double>::infinity();
  const Waypoint& a = g.waypoints[k - 1];
  const Waypoint& b = g.waypoints[k];
  const double L = std::hypot(b.x - a.x, b.y - a.y);
  const double to_plane = L - line_coordinates(a, b, p).y();
  const double to_circle = (p - Eigen::Vector2d(b.x, b.y)).norm() - g.acceptance_radius;
  const double v = std::max(std::abs(speed), 0.1);
  return std::max(std::min(to_plane, to_circle), 0.05 * L) / v;
}

namespace {

// Heading mode's one turn with an end, started by t.
bool in_timed_turn(const Guidance& g, double t) {
  return g.mode == Guidance::Mode::heading && g.turn && g.turn_angle > 0.0 && t >= g.turn_start;
}

}  // namespace

double turn_end_step_bound(const Guidance& g, double t, double turned, double speed) {
  if (!in_timed_turn(g, t) || turned >= g.turn_angle || !(speed > 0.0)) return std::numeric_limits<double>::infinity();
  return std::max((g.turn_angle - turned) * g.turn_radius / speed * (1.0 + 1e-6), 1e-3);
}

bool turn_ended(const Guidance& g, double t, double turned) { return in_timed_turn(g, t) && turned >= g.turn_angle; }

int next_waypoint(const Guidance& g, const Eigen::Vector2d& p, int k) {
  const int n = static_cast<int>(g.waypoints.size());
  while (k >= 1 && k < n) {
    const Waypoint& a = g.waypoints[k - 1];
    const Waypoint& b = g.waypoints[k];
    const double L = std::hypot(b.x - a.x, b.y - a.y);
    const bool inside = (p - Eigen::Vector2d(b.x, b.y)).norm() < g.acceptance_radius;
    if (!inside && line_coordinates(a, b, p).y() < L) break;
    ++k;
  }
  return k;
}

}  // namespace towsim
