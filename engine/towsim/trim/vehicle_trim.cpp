// The coupled steady straight tow with the tow vehicle at the top end (trim.hpp).
#include <Eigen/Dense>
#include <cmath>
#include <algorithm>
#include <array>
#include <map>
#include <sstream>

#include "towsim/coupling/derivative.hpp"
#include "towsim/physics/lifting_surface.hpp"
#include "towsim/physics/mast.hpp"
#include "towsim/physics/pid.hpp"
#include "towsim/physics/propulsion.hpp"
#include "towsim/physics/rigid_body.hpp"
#include "towsim/trim/format.hpp"
#include "towsim/trim/hold_warning.hpp"
#include "towsim/trim/trim.hpp"

namespace towsim {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Candidate {
  double U, c_pitch, c_depth, n;
};

// Surface i's deflection for a candidate's pitch and depth commands, within its limit.
double trim_deflection(const Vehicle& v, const Candidate& c, int i) {
  double d = 0.0;  // summed from +0, so that a surface without these channels (the rudder) is at +0, not -0
  for (const int k : {kChPitch, kChDepth}) d += v.allocation(i, k) * (k == kChPitch ? c.c_pitch : c.c_depth);
  const double lim = v.surfaces[i].actuator.deflection_limit;
  return std::clamp(d, -lim, lim);
}

class VehicleTrimmer {
 public:
  explicit VehicleTrimmer(const Model& m) : m_(m), v_(m.top.vehicle), L_(m.layout), s_(m), xdot_(m.layout.size) {}

  // The steady attitude and depth of a candidate. A loop whose integral cannot hold its command alone (at
  // its anti-windup limit, or without integral action) holds it with a steady error: kp e = need - held.
  double pitch_of(const Candidate& c) const { return held_at(v_.pitch_setpoint, v_.loops[kChPitch], c.c_pitch); }
  double depth_of(const Candidate& c) const { return held_at(v_.depth_setpoint, v_.loops[kChDepth], c.c_depth); }

  // The state for a candidate: the vehicle in steady flight, the cable and towfish trimmed behind it.
  Eigen::VectorXd state(const Candidate& c, bool limited) {
    R_ = quat_from_euler(v_.roll_setpoint, pitch_of(c), v_.guidance.heading).toRotationMatrix();
    r_o_ = Eigen::Vector3d(0.0, 0.0, depth_of(c));
    Eigen::VectorXd x = Eigen::VectorXd::Zero(L_.size);
    const Eigen::Vector3d dir(std::cos(v_.guidance.heading), std::sin(v_.guidance.heading), 0.0);
    const Eigen::Vector3d V = c.U * dir + m_.env.current_n;
    const BodySlots& B = L_.top;
    const Eigen::Quaterniond q(R_);
    x.segment<3>(B.pose) = r_o_;
    x.segment<4>(B.pose + 3) << q.w(), q.x(), q.y(), q.z();
    x.segment<3>(B.pose + 7) = R_.transpose() * V;
    const double channel[kChannels] = {0.0, c.c_pitch, c.c_depth, 0.0};
    for (int i = 0; i < B.surfaces; ++i) x[B.actuator(i)] = trim_deflection(v_, c, i);
    for (int k = 0; k < kChannels; ++k) x[B.control + k] = integral(v_.loops[k], channel[k]);
    const Propulsion& p = v_.propulsion;
    x[B.engine] = c.n;
    const double err = p.rpm_setpoint - 60.0 * p.gear_ratio * c.n;
    // The governor's integral in equilibrium (physics/pid.hpp): at full rack, the demand exceeds 1 by
    // err ki T_t, where the back-calculation balances the rpm error.
    const double demand = limited ? 1.0 + err * p.governor_ki * kAntiWindupTracking : rack_;
    x[B.engine + 1] = p.governor_ki > 0 ? (demand - p.governor_kp * err) / p.governor_ki : 0.0;
    for (int i = 0; i < B.tank_count; ++i) x[B.tanks + i] = v_.tanks[i].initial;
    x[B.fuel] = v_.fuel.initial_fill;
    x[B.guidance] = v_.guidance.heading;
    x[B.guidance + 2] = 1.0;  // on the line from the first waypoint to the second
    if (L_.links > 0) place_cable(c.U, V, x);
    return x;
  }

  // Residuals: surge, heave and pitch accelerations, and the shaft acceleration (scaled to comparable size).
  Eigen::Vector4d residual(const Candidate& c, bool limited) {
    const Eigen::VectorXd x = state(c, limited);
    calc_derivative(m_, 0.0, x, s_, xdot_);
    const int o = L_.top.pose + 7;
    return Eigen::Vector4d(xdot_[o], xdot_[o + 2], 10.0 * xdot_[o + 4], limited ? xdot_[L_.top.engine] : 0.0);
  }

  double rack_needed(const Candidate& c) {
    const Eigen::VectorXd x = state(c, false);
    calc_derivative(m_, 0.0, x, s_, xdot_);
    const Propulsion& p = v_.propulsion;
    const double rpm = 60.0 * p.gear_ratio * c.n, rpm_q = std::max(rpm, p.power_rpm.front());
    const double q_max = engine_max_power(p, rpm_q) / (2.0 * kPi * rpm_q / 60.0);
    return s_.top_out.propulsion.prop_torque / (p.efficiency * p.gear_ratio * q_max);
  }

  void set_rack(double r) { rack_ = r; }
  const Eigen::Matrix3d& attitude() const { return R_; }  ///< of the last state built
  Scratch& scratch() { return s_; }
  const Eigen::VectorXd& xdot() const { return xdot_; }
  SteadyState cable_trim;
  std::string warning;

 private:
  const Model& m_;
  const Vehicle& v_;
  const StateLayout& L_;
  Scratch s_;
  Eigen::VectorXd xdot_;
  Eigen::Matrix3d R_;
  Eigen::Vector3d r_o_;
  double rack_ = 0.5;
  std::map<std::array<double, 3>, SteadyState> cache_;  ///< by speed and tow point (x, z)

  // The integral with which the loop gives `command` in steady flight (physics/pid.hpp).
  static double integral(const Pid& k, double command) { return loop_hold(k, command).integral; }

  // Cable and towfish trimmed behind a prescribed point at the vehicle's tow point and velocity.
  void place_cable(double U, const Eigen::Vector3d& V, Eigen::VectorXd& x) {
    const Eigen::Vector3d tow = r_o_ + R_ * v_.tow_point_b;
    const std::array<double, 3> key{U, tow.x(), tow.z()};
    auto it = cache_.find(key);
    if (it == cache_.end()) {
      Model p = m_;
      p.top = CableEnd{};
      p.top.type = CableEnd::Type::prescribed;
      p.tow = TowPointMotion{};
      p.tow.kind = TowPointMotion::Kind::straight;
      p.tow.speed = V.norm();
      p.tow.heading = std::atan2(V.y(), V.x());
      p.tow.start_n = tow;
      p.layout = make_layout(p);
      TrimOptions o;
      o.nearest_depth = true;
      it = cache_.emplace(key, trim(p, o)).first;
      if (cache_.size() > 64) cache_.erase(cache_.begin() == it ? std::next(cache_.begin()) : cache_.begin());
    }
    cable_trim = it->second;
    x.segment(L_.joint_offset, L_.size - L_.joint_offset) = cable_trim.x;
  }
};

// Newton with a finite-difference Jacobian on (U, c_pitch, c_depth), and n too when power limited (rack at 1);
// otherwise the shaft stays at its set point and the rack that balances it is found afterwards.
bool newton(VehicleTrimmer& t, Candidate& c, bool limited) {
  auto pack = [](const Candidate& k) { return Eigen::Vector4d(k.U, k.c_pitch, k.c_depth, k.n); };
  auto unpack = [](const Eigen::Vector4d& v) { return Candidate{v[0], v[1], v[2], v[3]}; };
  const int n = limited ? 4 : 3;
  Eigen::Vector4d z = pack(c);
  const Eigen::Vector4d step(1e-4, 1e-5, 1e-5, 1e-4);
  for (int it = 0; it < 60; ++it) {
    const Eigen::Vector4d r = t.residual(unpack(z), limited);
    if (!r.allFinite()) return false;
    if (r.head(n).norm() < 1e-10) {
      c = unpack(z);
      return true;
    }
    Eigen::MatrixXd J(n, n);
    for (int k = 0; k < n; ++k) {
      Eigen::Vector4d zp = z;
      zp[k] += step[k];
      J.col(k) = (t.residual(unpack(zp), limited) - r).head(n) / step[k];
    }
    Eigen::VectorXd dz = -J.fullPivLu().solve(r.head(n));
    if (!dz.allFinite()) return false;
    // Damped: at most 0.5 m/s of speed, 3 deg of command, 2 rev/s per iteration.
    double scale = 1.0;
    const double lim[4] = {0.5, 0.05, 0.05, 2.0};
    for (int k = 0; k < n; ++k) scale = std::min(scale, lim[k] / std::max(std::abs(dz[k]), 1e-300));
    z.head(n) += scale * dz;
    z[0] = std::max(z[0], 0.05);
    z[3] = std::max(z[3], 0.05);
  }
  c = unpack(z);
  return t.residual(c, limited).head(n).norm() < 1e-6;
}

// Newton, and if it fails, Newton again from the depth command's far side. Between a plane's stall and its
// deflection limit its lift falls as the command grows; beyond the limit the deflection stays and the depth
// loop's steady error goes on growing, so the vehicle runs deeper and the mast's buoyancy takes the load.
// From a start near zero Newton can stall in the dip between the two (the heave residual has a local
// minimum of its size near the lift's maximum) while a steady flight exists on the far branch. Returns
// false with c at the first attempt's last iterate (newton leaves c where it stopped, or at its start when
// the residual there is not finite).
bool solve(VehicleTrimmer& t, Candidate& c, bool limited) {
  const Candidate start = c;
  if (newton(t, c, limited)) return true;
  const Candidate failed = c;
  if (std::abs(failed.c_depth) < 1e-3) return false;  // no far side to start from (e.g. a non-finite start)
  for (const double f : {1.5, 2.0, 3.0}) {
    Candidate far = start;
    far.U = failed.U;
    far.c_depth = f * failed.c_depth;
    if (newton(t, far, limited)) {
      c = far;
      return true;
    }
  }
  c = failed;
  (void)t.residual(c, limited);  // the trimmer's cable trim is the failed iterate's again, for the message
  return false;
}

// The planes that the last candidate's commands put into their stall (where the blend of
// physics/lifting_surface.cpp begins; in the straight trim the flow meets them nearly
// head on, so the deflection is their incidence): near its maximum lift a plane gives no more for more
// command, and the iteration cannot balance the tow's pull with it.
std::string stalled_planes(const Vehicle& v, const Candidate& c) {
  std::string names;
  for (int i = 0; i < v.surface_count(); ++i) {
    const LiftingSurface& f = v.surfaces[i];
    const double d = trim_deflection(v, c, i);
    if (std::abs(d) <= f.stall_angle - stall_blend_half_width(f)) continue;
    names += (names.empty() ? "" : ", ") + f.name + " " + fmt(d * 180.0 / kPi, 1) + " (stall " +
             fmt(f.stall_angle * 180.0 / kPi, 1) + ")";
  }
  if (names.empty()) return "";
  return "; the first attempt's last iterate had planes at their stall (" + names +
         " deg): near their maximum lift, more command gives no more, the likely reason that no balance with "
         "this tow was found";
}

}  // namespace

SteadyState trim_with_vehicle(const Model& m) {
  const Vehicle& v = m.top.vehicle;
  const Propulsion& p = v.propulsion;
  VehicleTrimmer t(m);
  const double n_set = p.rpm_setpoint / (60.0 * p.gear_ratio);
  Candidate c{5.0, 0.0, 0.0, n_set};
  bool limited = false;
  // Rack free: the shaft at its set point; the governor's integral then holds the rack that balances it.
  bool ok = solve(t, c, false);
  double rack = ok ? t.rack_needed(c) : NAN;
  if (ok && rack > 1.0) {
    limited = true;
    ok = solve(t, c, true);
    rack = 1.0;
  }
  if (!ok) {
    // A towfish out of reach rides at its wing's limit and can load the vehicle beyond what it can carry:
    // say so, since it is often the cause.
    const std::string fish = t.cable_trim.unreachable.empty()
                                 ? ""
                                 : "; at the last speed tried the towfish's depth was out of reach too (" +
                                       t.cable_trim.unreachable + ")";
    throw TrimError("no steady flight of the tow vehicle found at " + fmt(p.rpm_setpoint, 0) +
                    " rpm (speed, plane commands and shaft speed did not converge)" + stalled_planes(v, c) + fish);
  }
  t.set_rack(rack);
  // The towfish's depth is judged at the speed the vehicle settles to, not at the speeds tried on the way.
  if (!t.cable_trim.unreachable.empty()) throw TrimError(t.cable_trim.unreachable);
  SteadyState ss = t.cable_trim;
  ss.x = t.state(c, limited);
  Scratch& s = t.scratch();
  Eigen::VectorXd xd(m.layout.size);
  calc_derivative(m, 0.0, ss.x, s, xd);
  VehicleTrim& vt = ss.vehicle;
  vt.present = true;
  vt.speed = c.U;
  vt.depth = t.depth_of(c);
  vt.pitch = t.pitch_of(c);
  vt.engine_rpm = 60.0 * p.gear_ratio * c.n;
  vt.rack = s.top_out.propulsion.rack;
  vt.power = s.top_out.propulsion.engine_power;
  vt.thrust = s.top_out.propulsion.effective_thrust;
  vt.power_limited = limited && power_limited(p, 1.0, vt.engine_rpm);
  vt.tow_tension = s.tow_force_n.norm();
  vt.channels = {0.0, c.c_pitch, c.c_depth, 0.0};
  vt.deflections = s.top_out.deflection;
  for (const int k : {kChPitch, kChDepth}) {
    const char* loop = k == kChPitch ? "pitch" : "depth";
    // A loop without a proportional term holds only its feed-forward and integral: beyond that no steady
    // error makes up the command, and the trim's attitude or depth would not be where the run stays.
    const auto [lo, hi] = loop_range(v.loops[k]);
    if (vt.channels[k] < lo || vt.channels[k] > hi)
      throw TrimError("no steady flight of the tow vehicle: its " + std::string(loop) + " loop would need " +
                      fmt(vt.channels[k] * 180.0 / kPi) + " deg, and without a proportional term it gives " +
                      fmt(lo * 180.0 / kPi) + " to " + fmt(hi * 180.0 / kPi) + " deg");
    add_hold_warning(ss.warning, ss.shortfall, "vehicle", loop, v.loops[k], vt.channels[k],
                     k == kChPitch ? "pitch " + fmt(vt.pitch * 180.0 / kPi) + " deg (set point " +
                                         fmt(v.pitch_setpoint * 180.0 / kPi) + ")"
                                   : "depth " + fmt(vt.depth) + " m (set point " + fmt(v.depth_setpoint) + ")");
  }
  // A plane at its stop: the loop's command is not what the plane gives, and nothing is left to manoeuvre.
  std::string stops;
  for (int i = 0; i < v.surface_count(); ++i)
    if (std::abs(vt.deflections[i]) >= v.surfaces[i].actuator.deflection_limit * (1.0 - 1e-9))
      stops += (stops.empty() ? "" : ", ") + v.surfaces[i].name + " " + fmt(vt.deflections[i] * 180.0 / kPi, 1);
  if (!stops.empty())
    append_warning(ss.warning, "at their deflection limit in the trim: " + stops +
                                   " deg (no authority left for a disturbance or a turn)");
  // Balanced with its mast's top under water is not flight for a vehicle whose engine breathes through it
  // (the run would stop at once, run.cpp).
  const double top = mast_top_depth(v.mast, Eigen::Vector3d(0.0, 0.0, vt.depth), t.attitude());
  if (top > v.mast_top_limit)
    throw TrimError("no steady flight of the tow vehicle with its mast's top " +
                    (v.mast_top_limit > 0.0 ? "within " + fmt(v.mast_top_limit) + " m of the surface"
                                            : std::string("above water")) +
                    " at " + fmt(p.rpm_setpoint, 0) + " rpm: its trim balances at " + fmt(vt.depth) +
                    " m depth, the top " + fmt(top) + " m under (beyond vehicle.limits.mast_top_depth_m " +
                    fmt(v.mast_top_limit) + ")");
  if (vt.power_limited)
    append_warning(ss.warning, "power limited: " + fmt(vt.engine_rpm, 0) + " rpm of the " + fmt(p.rpm_setpoint, 0) +
                                   " rpm set point");
  if (m.layout.links > 0) ss.tension_top = vt.tow_tension;
  return ss;
}

}  // namespace towsim
