#include "towsim/physics/towfish_control.hpp"

#include <algorithm>
#include <cmath>

#include "towsim/physics/pid.hpp"

namespace towsim {

ControlMeasurement measure_towfish(const Towfish&, const Eigen::Vector3d& r_n, const Eigen::Matrix3d& R_nb,
                                   const Vec6& nu, const Eigen::Vector3d& current_n) {
  ControlMeasurement m;
  const Eigen::Vector3d euler = euler_zyx(R_nb);
  const Eigen::Vector3d v_n = R_nb * nu.head<3>();
  const Eigen::Vector3d v_r = nu.head<3>() - R_nb.transpose() * current_n;
  m.depth = r_n.z();
  m.depth_rate = v_n.z();
  m.roll = euler.x();
  m.pitch = euler.y();
  m.sideslip = std::atan2(v_r.y(), std::max(std::abs(v_r.x()), 1e-6));
  m.rates = nu.tail<3>();
  m.speed = v_r.norm();
  return m;
}

double fin_gain_factor(const TowfishControl& c, double u) {
  if (!(c.schedule_speed > 0.0)) return 1.0;
  // (u0 / u)^2 grows without bound as the towfish stops; its corner at the cap is rounded (continuous slope
  // for the implicit steps' Newton iteration), and a speed below 1 mm/s counts as that.
  const double r = c.schedule_speed / std::max(u, 1e-3);
  return soft_limit(r * r, c.schedule_max);
}


ControlOutput towfish_control(const TowfishControl& c, const ControlMeasurement& m, const double* I) {
  ControlOutput out;
  const double g = fin_gain_factor(c, m.speed);
  out.wing = pid_loop(c.depth, c.depth_setpoint - m.depth, m.depth_rate, I[0], out.d_integral[0]);
  out.channel[1] = pid_loop(scheduled(c.pitch, g), c.pitch_setpoint - m.pitch, m.rates.y(), I[1], out.d_integral[1]);
  out.channel[0] = pid_loop(scheduled(c.roll, g), c.roll_setpoint - m.roll, m.rates.x(), I[2], out.d_integral[2]);
  out.channel[2] = pid_loop(scheduled(c.yaw, g), m.sideslip, m.rates.z(), I[3], out.d_integral[3]);
  if (!c.enabled) {
    out.wing = c.depth.feed_forward;
    out.channel = Eigen::Vector3d(c.roll.feed_forward, c.pitch.feed_forward, c.yaw.feed_forward);
    for (double& d : out.d_integral) d = 0.0;
  }
  return out;
}

}  // namespace towsim
