#include "towsim/trim/trim.hpp"

#include <cmath>
#include <functional>
#include <sstream>

#include "towsim/physics/cable_loads.hpp"
#include "towsim/physics/pid.hpp"
#include "towsim/physics/rigid_body.hpp"
#include "towsim/trim/format.hpp"
#include "towsim/trim/hold_warning.hpp"
#include "towsim/physics/tow_point.hpp"
#include "towsim/physics/towfish_control.hpp"
#include "towsim/physics/towfish_loads.hpp"

namespace towsim {

using Eigen::Vector3d;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Plane {
  Vector3d V;      ///< tow velocity (every point's velocity in steady tow)
  Vector3d trail;  ///< horizontal unit vector downstream of the tow point (relative flow direction)
};

Plane tow_plane(const Model& m) {
  const TowPointState tp = tow_point(m.tow, 0.0);
  Plane p{tp.v, Vector3d::Zero()};
  Vector3d w = m.env.current_n - tp.v;
  w.z() = 0.0;
  p.trail = w.norm() > 1e-9 ? Vector3d(w / w.norm())
                            : Vector3d(std::cos(m.tow.heading), std::sin(m.tow.heading), 0.0);
  return p;
}

Vector3d direction(const Plane& p, double phi) { return std::cos(phi) * p.trail + std::sin(phi) * Vector3d::UnitZ(); }

// Brent-free robust root: bisection with secant steps (Illinois) on [a, b], f(a) f(b) <= 0.
double find_root(const std::function<double(double)>& f, double a, double b, double fa, double fb, double tol) {
  int side = 0;
  for (int it = 0; it < 200 && std::abs(b - a) > tol; ++it) {
    const double c = (fa * b - fb * a) / (fa - fb);
    const double fc = f(c);
    if (fc * fb > 0) {
      b = c;
      fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else if (fa * fc > 0) {
      a = c;
      fa = fc;
      if (side == 1) fb *= 0.5;
      side = 1;
    } else {
      return c;
    }
  }
  return 0.5 * (a + b);
}

struct Marched {
  std::vector<Vector3d> e;  // per link
  std::vector<double> T;
  Vector3d top_force, end_offset;  // force on the tow vehicle; cable end relative to the tow point
  bool ok = true;
};

// Marches the steady discrete cable up from a known force G_end = F_ext (end body load in NED).
Marched march(const Model& m, const Plane& p, const Vector3d& F_end) {
  const int N = m.cable.links();
  const Cable& c = m.cable;
  Marched out;
  out.e.assign(N, Vector3d::Zero());
  out.T.assign(N, 0.0);
  Vector3d A = F_end;  // known part of T_k e_k
  double phi = 0.5 * kPi;
  for (int k = N; k >= 1; --k) {
    const double L = c.link_length[k - 1];
    auto G = [&](double ph) { return Vector3d(A + 0.5 * link_load(c, m.env, direction(p, ph), p.V, L)); };
    // Residual: the component of G normal to e in the tow plane (zero when the link is aligned with G).
    auto res = [&](double ph) {
      const Vector3d n = -std::sin(ph) * p.trail + std::cos(ph) * Vector3d::UnitZ();
      return G(ph).dot(n);
    };
    // Newton (secant) from the previous link's angle; a scan and bisection if it fails.
    double x0 = phi, x1 = phi + 1e-4, f0 = res(x0), f1 = res(x1);
    bool conv = false;
    for (int it = 0; it < 40; ++it) {
      if (std::abs(f1) < 1e-12 * (1.0 + G(x1).norm())) {
        conv = true;
        break;
      }
      if (f1 == f0) break;
      const double x2 = std::clamp(x1 - f1 * (x1 - x0) / (f1 - f0), -0.5 * kPi, 0.5 * kPi);
      x0 = x1;
      f0 = f1;
      x1 = x2;
      f1 = res(x1);
    }
    if (!conv || G(x1).dot(direction(p, x1)) <= 0.0) {
      conv = false;
      constexpr int kScan = 181;
      double prev = -0.5 * kPi, fprev = res(prev);
      for (int i = 1; i < kScan && !conv; ++i) {
        const double cur = -0.5 * kPi + kPi * i / (kScan - 1), fcur = res(cur);
        if (fprev * fcur <= 0.0) {
          const double r = find_root(res, prev, cur, fprev, fcur, 1e-13);
          if (G(r).dot(direction(p, r)) > 0.0) {
            x1 = r;
            conv = true;
          }
        }
        prev = cur;
        fprev = fcur;
      }
    }
    if (!conv) {
      out.ok = false;
      return out;
    }
    phi = x1;
    const Vector3d e = direction(p, phi);
    const Vector3d half = 0.5 * link_load(c, m.env, e, p.V, L);
    out.e[k - 1] = e;
    out.T[k - 1] = (A + half).dot(e);
    A = A + half + half;  // next link carries this link's upper half load too
  }
  out.top_force = A;  // T_1 e_1 plus the top half of link 1: the force on the tow vehicle
  out.end_offset.setZero();
  for (int k = 1; k <= N; ++k) out.end_offset += c.link_length[k - 1] * out.e[k - 1];
  return out;
}

// Towfish in steady tow: pose, loads and the moment about its tow point for given wing and pitch commands.
struct FishTrim {
  Eigen::Matrix3d R;
  Vec6 nu;
  std::vector<double> defl;
  Vector3d F_n;     // non-cable load on the body, NED
  double moment_y;  // pitch moment about the tow point (body)
};

// The steady depth and pitch with which the towfish's loops give a command: the set point, less the steady
// error a loop leaves when its integral cannot hold the command alone (no integral, or within its limit's
// rounded corner; physics/pid.hpp), so that the trim is an equilibrium of the dynamics there too.
double steady_depth(const Towfish& f, double wing) { return held_at(f.control.depth_setpoint, f.control.depth, wing); }
// The pitch loop as it acts in the steady tow: its gains scheduled at the towfish's speed through the water.
Pid trim_pitch_loop(const Model& m, const Plane& p) {
  const TowfishControl& c = m.bottom.towfish.control;
  return scheduled(c.pitch, fin_gain_factor(c, (p.V - m.env.current_n).norm()));
}
double steady_pitch(const Towfish& f, const Pid& pitch_loop, double pitch_cmd) {
  return held_at(f.control.pitch_setpoint, pitch_loop, pitch_cmd);
}

FishTrim fish_loads(const Model& m, const Plane& p, double wing, double pitch_cmd) {
  const Towfish& f = m.bottom.towfish;
  FishTrim ft;
  const double heading = std::atan2(-p.trail.y(), -p.trail.x());
  const double yaw = (m.env.current_n - p.V).head<2>().norm() > 1e-9 ? heading : m.tow.heading;
  const double pitch = steady_pitch(f, trim_pitch_loop(m, p), pitch_cmd);
  ft.R = quat_from_euler(f.control.roll_setpoint, pitch, yaw).toRotationMatrix();
  ft.nu.setZero();
  ft.nu.head<3>() = ft.R.transpose() * p.V;
  ft.defl.assign(f.surfaces.size(), 0.0);
  ft.defl[0] = std::clamp(wing, -f.surfaces[0].actuator.deflection_limit, f.surfaces[0].actuator.deflection_limit);
  for (int i = 0; i < f.fins(); ++i) ft.defl[i + 1] = f.fin_mixing(i, 1) * pitch_cmd;
  const Vec6 tau = towfish_loads(f, m.env, ft.R, ft.nu, ft.defl.data());
  ft.F_n = ft.R * tau.head<3>();
  ft.moment_y = (tau.tail<3>() - f.tow_point_b.cross(tau.head<3>())).y();
  return ft;
}

double fin_pitch_limit(const Towfish& f) {
  double lim = INFINITY;
  for (int i = 0; i < f.fins(); ++i)
    if (std::abs(f.fin_mixing(i, 1)) > 1e-12)
      lim = std::min(lim, f.surfaces[i + 1].actuator.deflection_limit / std::abs(f.fin_mixing(i, 1)));
  return lim;
}

// Writes joints 1..N (those in the state) from the tow point and link directions.
void place_joints(const Model& m, const std::vector<Vector3d>& e, const Vector3d& r0, const Vector3d& V,
                  Eigen::VectorXd& x) {
  Vector3d r = r0;
  for (int j = 1; j <= m.layout.free_joints; ++j) {
    r += m.cable.link_length[j - 1] * e[j - 1];
    x.segment<3>(m.layout.joint(j)) = r;
    x.segment<3>(m.layout.joint(j) + 3) = V;
  }
}

void place_towfish(const Model& m, const Eigen::Matrix3d& R, const Vector3d& r_tow_n, const Vec6& nu,
                   const std::vector<double>& defl, Eigen::VectorXd& x) {
  const Towfish& f = m.bottom.towfish;
  const int o = m.layout.bottom.pose;
  const Eigen::Quaterniond q(R);
  x.segment<3>(o) = r_tow_n - R * f.tow_point_b;
  x.segment<4>(o + 3) << q.w(), q.x(), q.y(), q.z();
  x.segment<6>(o + 7) = nu;
  for (int i = 0; i < m.layout.bottom.surfaces; ++i) {
    x[m.layout.bottom.actuator(i)] = defl[i];
    x[m.layout.bottom.actuator(i) + 1] = 0.0;
  }
}

// Sets each integral so that the PID output equals the trim command with dI/dt = 0 (physics/pid.hpp). Where
// the integral alone cannot give it, the loop holds it with the steady error that the trim has put in the
// towfish's depth or pitch (steady_depth, steady_pitch), and the warning says so.
double integral_for(const Pid& k, double command, SteadyState& ss, const char* loop, const std::string& result) {
  add_hold_warning(ss.warning, ss.shortfall, "towfish", loop, k, command, result);
  return loop_hold(k, command).integral;
}

}  // namespace

SteadyState trim(const Model& m, const TrimOptions& options) {
  if (m.top.type == CableEnd::Type::vehicle) return trim_with_vehicle(m);
  if (m.bottom.type == CableEnd::Type::anchor) throw TrimError("a cable fixed at both ends has no steady tow");
  if (m.tow.kind == TowPointMotion::Kind::table)
    throw TrimError("trim needs a straight or turn tow-point motion (it trims the initial straight leg)");
  const Plane p = tow_plane(m);
  const Vector3d r0 = tow_point(m.tow, 0.0).p;
  SteadyState ss;
  ss.x = Eigen::VectorXd::Zero(m.layout.size);
  Marched cab;

  if (m.bottom.type == CableEnd::Type::towfish) {
    const Towfish& f = m.bottom.towfish;
    // Without flow the wing and fins give no force: there is no steady tow to find, and the fins' search
    // below would only say that they cannot balance pitch.
    if ((p.V - m.env.current_n).norm() < 1e-6)
      throw TrimError("no steady tow: the tow point does not move through the water, so the towfish's wing and fins have no "
                      "flow to hold its depth and pitch (give the tow point a speed, or start from initial.shape: straight)");
    const double wing_lim = f.surfaces[0].actuator.deflection_limit;
    const double pitch_lim = fin_pitch_limit(f);
    // The commands within the surfaces' limits that the loops can give in steady flight (all, with a
    // proportional term; a loop without one holds only its feed-forward and integral).
    const auto [depth_lo, depth_hi] = loop_range(f.control.depth);
    const auto [pitch_lo_loop, pitch_hi_loop] = loop_range(f.control.pitch);
    const double pitch_lo = std::max(-pitch_lim, pitch_lo_loop), pitch_hi = std::min(pitch_lim, pitch_hi_loop);
    double pitch_cmd = 0.0;
    // Inner solve: the pitch-fin command that zeroes the moment about the tow point.
    auto solve_pitch = [&](double wing) {
      auto g = [&](double c) { return fish_loads(m, p, wing, c).moment_y; };
      const double ga = g(pitch_lo), gb = g(pitch_hi);
      if (!(pitch_lo < pitch_hi) || ga * gb > 0.0) return std::numeric_limits<double>::quiet_NaN();
      return find_root(g, pitch_lo, pitch_hi, ga, gb, 1e-12);
    };
    auto depth_of = [&](double wing) {
      pitch_cmd = solve_pitch(wing);
      if (!std::isfinite(pitch_cmd)) return std::numeric_limits<double>::quiet_NaN();
      const FishTrim ft = fish_loads(m, p, wing, pitch_cmd);
      const Marched mc = march(m, p, ft.F_n);
      if (!mc.ok) return std::numeric_limits<double>::quiet_NaN();
      return (r0 + mc.end_offset - ft.R * f.tow_point_b).z();
    };
    const double z_ref = f.control.depth_setpoint;
    // The wing range over which the fins can balance pitch: shrink each end toward the middle
    // (bisection on the boundary of the balanced range) when the fins saturate at the wing's limit.
    double lo = std::max(-wing_lim, depth_lo), hi = std::min(wing_lim, depth_hi);
    const bool loop_bound = lo > -wing_lim || hi < wing_lim;
    const double mid = 0.5 * (lo + hi), mid_z = depth_of(mid);
    auto shrink = [&](double end) {
      if (std::isfinite(depth_of(end))) return end;
      if (!std::isfinite(mid_z)) return std::numeric_limits<double>::quiet_NaN();
      double good = mid, bad = end;
      for (int it = 0; it < 40; ++it) {
        const double m = 0.5 * (good + bad);
        (std::isfinite(depth_of(m)) ? good : bad) = m;
      }
      return good;
    };
    lo = shrink(lo);
    hi = shrink(hi);
    const double za = std::isfinite(lo) ? depth_of(lo) : lo, zb = std::isfinite(hi) ? depth_of(hi) : hi;
    if (!std::isfinite(za) || !std::isfinite(zb))
      throw TrimError("no pitch equilibrium: the tail fins cannot balance the towfish near its pitch set point of " +
                      fmt(f.control.pitch_setpoint * 180.0 / kPi) + " deg within " + fmt(pitch_lo * 180.0 / kPi) +
                      " to " + fmt(pitch_hi * 180.0 / kPi) + " deg" +
                      (pitch_lo > -pitch_lim || pitch_hi < pitch_lim ? " (what its pitch loop, without a proportional "
                                                                       "term, can give)"
                                                                     : ""));
    // The towfish at the depth its loop settles to with this wing command: the set point, unless its
    // integral cannot hold the command alone.
    auto miss = [&](double w) { return depth_of(w) - steady_depth(f, w); };
    const double ma = miss(lo), mb = miss(hi);
    double wing = 0.0;
    if (ma * mb > 0.0) {
      ss.unreachable = "no equilibrium: depth set point " + fmt(z_ref) + " m cannot be reached at " +
                       fmt(m.tow.speed) + " m/s with " + fmt(m.cable.scope(), 1) + " m of cable; the wing holds the towfish between " +
                       (std::min(za, zb) < 0.0 ? std::string("the surface") : fmt(std::min(za, zb)) + " m") + " and " +
                       fmt(std::max(za, zb)) +
                       " m with the fins balancing pitch (wing " + fmt(lo * 180.0 / kPi, 1) + " to " +
                       fmt(hi * 180.0 / kPi, 1) + " deg" +
                       (loop_bound ? ", what its depth loop, without a proportional term, can give)" : ")");
      if ((za - z_ref) * (zb - z_ref) <= 0.0)
        ss.unreachable += ", but near its limit the depth loop's integral cannot hold the command alone, and its "
                          "steady error leaves the towfish short of the set point";
      if (!options.nearest_depth) throw TrimError(ss.unreachable);
      wing = std::abs(ma) < std::abs(mb) ? lo : hi;
    } else {
      wing = find_root(miss, lo, hi, ma, mb, 1e-12);
    }
    pitch_cmd = solve_pitch(wing);
    const FishTrim ft = fish_loads(m, p, wing, pitch_cmd);
    cab = march(m, p, ft.F_n);
    place_joints(m, cab.e, r0, p.V, ss.x);
    place_towfish(m, ft.R, r0 + cab.end_offset, ft.nu, ft.defl, ss.x);
    const int c = m.layout.bottom.control;
    const Pid pitch_loop = trim_pitch_loop(m, p);
    const double depth = steady_depth(f, wing), pitch = steady_pitch(f, pitch_loop, pitch_cmd);
    ss.x[c + 0] = integral_for(f.control.depth, wing, ss, "depth",
                               "depth " + fmt(depth) + " m (set point " + fmt(z_ref) + ")");
    ss.x[c + 1] = integral_for(pitch_loop, pitch_cmd, ss, "pitch",
                               "pitch " + fmt(pitch * 180.0 / kPi) + " deg (set point " +
                                   fmt(f.control.pitch_setpoint * 180.0 / kPi) + ")");
    ss.wing = wing;
    ss.pitch_command = pitch_cmd;
    ss.deflections = ft.defl;
    ss.pitch = pitch;
    ss.depth = ss.x[m.layout.bottom.pose + 2];
    ss.tension_bottom = (ft.F_n).norm();
  } else {
    Vector3d F_end = Vector3d::Zero();
    if (m.bottom.type == CableEnd::Type::sphere) {
      const SphereBody& b = m.bottom.sphere;
      const Vector3d u = p.V - m.env.current_n;
      F_end.z() += b.wet_weight;
      if (m.env.fluid_loads) F_end -= 0.5 * m.env.rho * b.drag_coeff * b.area * u.norm() * u;
    }
    cab = march(m, p, F_end);
    if (!cab.ok) throw TrimError("no steady cable shape found (the link equilibrium has no solution)");
    place_joints(m, cab.e, r0, p.V, ss.x);
    ss.depth = (r0 + cab.end_offset).z();
    ss.tension_bottom = F_end.norm();
  }
  if (!cab.ok) throw TrimError("no steady cable shape found (the link equilibrium has no solution)");
  ss.link_tension = cab.T;
  ss.tension_top = cab.top_force.norm();
  ss.layback = cab.end_offset.dot(p.trail);
  ss.top_angle = std::atan2(cab.top_force.z(), cab.top_force.dot(p.trail));
  ss.top_force_n = cab.top_force;
  return ss;
}

Eigen::VectorXd initial_state(const Model& m, std::string* trim_shortfall) {
  if (m.initial.shape == Initial::Shape::trim) {
    SteadyState ss = trim(m);
    if (trim_shortfall) *trim_shortfall = std::move(ss.shortfall);
    return std::move(ss.x);
  }
  Eigen::VectorXd x = Eigen::VectorXd::Zero(m.layout.size);
  const int N = m.cable.links();
  const Vector3d r0 = tow_point(m.tow, 0.0).p;
  std::vector<Vector3d> e(N);
  Vector3d V = Vector3d::Zero();
  if (m.initial.shape == Initial::Shape::straight) {
    const Plane p = tow_plane(m);
    V = p.V;
    e.assign(N, direction(p, m.initial.straight_angle));
  } else {
    // Arc through both fixed ends with exact link lengths (an inscribed polygon), sagging downward.
    const Vector3d chord = m.bottom.anchor_n - r0;
    const double D = chord.norm();
    const Vector3d u = chord / D;
    Vector3d n = Vector3d::UnitZ() - u.z() * u;
    n = n.norm() > 1e-9 ? Vector3d(n / n.norm()) : Vector3d::UnitX();
    auto half_angle = [&](double R) {
      double a = 0.0;
      for (double L : m.cable.link_length) a += std::asin(std::min(1.0, L / (2.0 * R)));
      return a;
    };
    double lmax = 0.0;
    for (double L : m.cable.link_length) lmax = std::max(lmax, L);
    // The chord 2 R sin(alpha(R)) grows with R toward the scope, on the minor arcs (alpha < pi/2) and on
    // the major ones (alpha up to pi: a span short against the scope); find the R that gives D.
    double lo = 0.5 * lmax, hi = 1e9;
    for (int it = 0; it < 200; ++it) {
      const double R = std::sqrt(lo * hi);
      const double a = half_angle(R);
      ((a >= kPi) || (2.0 * R * std::sin(a) < D) ? lo : hi) = R;
    }
    const double R = hi, alpha = half_angle(R);
    const Vector3d centre = r0 + 0.5 * D * u - R * std::cos(alpha) * n;
    double beta = -alpha;
    Vector3d prev = r0;
    for (int k = 1; k <= N; ++k) {
      beta += 2.0 * std::asin(std::min(1.0, m.cable.link_length[k - 1] / (2.0 * R)));
      const Vector3d pk = centre + R * (std::sin(beta) * u + std::cos(beta) * n);
      e[k - 1] = (pk - prev).normalized();
      prev = pk;
    }
  }
  place_joints(m, e, r0, V, x);
  if (m.bottom.type == CableEnd::Type::towfish) {
    const Eigen::Matrix3d R = quat_from_euler(0.0, 0.0, m.tow.heading).toRotationMatrix();
    Vector3d r_end = r0;
    for (int k = 0; k < N; ++k) r_end += m.cable.link_length[k] * e[k];
    Vec6 nu = Vec6::Zero();
    nu.head<3>() = R.transpose() * V;
    place_towfish(m, R, r_end, nu, std::vector<double>(m.layout.bottom.surfaces, 0.0), x);
  }
  return x;
}

}  // namespace towsim
