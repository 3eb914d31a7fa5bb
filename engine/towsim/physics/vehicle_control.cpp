#include "towsim/physics/vehicle_control.hpp"

#include <cmath>

#include "towsim/physics/pid.hpp"

namespace towsim {

VehicleMeasurement measure_vehicle(const Eigen::Vector3d& r_o, const Eigen::Matrix3d& R_nb, const Vec6& nu,
                                   const Vec6& nu_r) {
  VehicleMeasurement m;
  m.euler = euler_zyx(R_nb);
  m.depth = r_o.z();
  m.depth_rate = (R_nb * nu.head<3>()).z();
  m.rates = nu.tail<3>();
  m.speed = nu_r.head<3>().norm();
  m.position = r_o.head<2>();
  return m;
}

VehicleCommand vehicle_control(const Vehicle& v, double t, const VehicleMeasurement& m, const double* I,
                               const double* guidance) {
  VehicleCommand c{};
  c.guidance = guidance_law(v.guidance, {t, m.position, m.euler.z(), m.rates.z(), m.speed}, guidance);
  const double r_c = c.guidance.psi_rate;
  c.d_guidance[0] = r_c;
  c.d_guidance[1] = c.guidance.turned_rate;
  if (!v.control_enabled) {
    for (int k = 0; k < kChannels; ++k) c.channel[k] = v.loops[k].feed_forward;
    return c;
  }
  const double e_yaw = std::remainder(guidance[0] - m.euler.z(), 2.0 * 3.14159265358979323846);
  c.channel[kChRoll] = pid_loop(v.loops[kChRoll], v.roll_setpoint - m.euler.x(), m.rates.x(), I[kChRoll], c.d_integral[kChRoll]);
  c.channel[kChPitch] = pid_loop(v.loops[kChPitch], v.pitch_setpoint - m.euler.y(), m.rates.y(), I[kChPitch], c.d_integral[kChPitch]);
  c.channel[kChDepth] = pid_loop(v.loops[kChDepth], v.depth_setpoint - m.depth, m.depth_rate, I[kChDepth], c.d_integral[kChDepth]);
  c.channel[kChYaw] = pid_loop(v.loops[kChYaw], e_yaw, m.rates.z() - r_c, I[kChYaw], c.d_integral[kChYaw]);
  return c;
}

}  // namespace towsim
