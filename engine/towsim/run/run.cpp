#include "towsim/run/run.hpp"

#include <chrono>
#include <limits>
#include <cmath>
#include <optional>
#include <sstream>

#include "towsim/coupling/derivative.hpp"
#include "towsim/coupling/end.hpp"
#include "towsim/coupling/newton_matrix.hpp"
#include "towsim/integrate/ode.hpp"
#include "towsim/model/number_text.hpp"
#include "towsim/physics/mast.hpp"
#include "towsim/physics/rigid_body.hpp"
#include "towsim/physics/tow_point.hpp"
#include "towsim/run/breakpoints.hpp"
#include "towsim/run/events.hpp"
#include "towsim/run/recorder.hpp"
#include "towsim/run/stability.hpp"

namespace towsim {

namespace {

class CoupledSystem : public OdeSystem {
 public:
  CoupledSystem(const Model& m, SharedLoop* loop) : m_(m), s_(m) {
    if (m.sim.method == Simulation::Method::esdirk3) {
      newton_.emplace(m);
      newton_->share(loop);
    }
  }
  int size() const override { return m_.layout.size; }
  void derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot) override {
    calc_derivative(m_, std::min(t, t_left_), x, s_, xdot);
  }
  /// A step that ends on a schedule breakpoint sees the schedule as it was before it (its left limit):
  /// evaluations at or past t_break are made just before it. Infinity: no limit.
  void end_on_breakpoint(double t_break) {
    t_left_ = std::isfinite(t_break) ? std::nextafter(t_break, -std::numeric_limits<double>::infinity())
                                     : std::numeric_limits<double>::infinity();
  }
  void project(double t, Eigen::Ref<Eigen::VectorXd> x) override { project_state(m_, t, x); }
  void prepare_solve(double t, const Eigen::Ref<const Eigen::VectorXd>& x, double gh) override {
    gh_ = gh;
    prepare_drag_solve(m_, t, x, gh, s_);
  }
  void solve(Eigen::Ref<Eigen::VectorXd> rhs) override { apply_drag_solve(m_, s_, gh_, rhs); }
  bool has_newton() const override { return newton_.has_value(); }
  void newton_jacobian(double t, const Eigen::Ref<const Eigen::VectorXd>& x) override {
    evaluations += newton_->evaluate(t, x, s_);
  }
  bool newton_factor(double gh) override { return newton_->factor(gh); }
  void newton_solve(Eigen::Ref<Eigen::VectorXd> rhs) override { newton_->solve(rhs); }
  void newton_at(double t, const Eigen::Ref<const Eigen::VectorXd>& x) override { newton_->turn_to(t, x); }
  void magnitudes(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> mag) const override {
    state_magnitudes(m_, x, mag);
  }
  void newton_magnitudes(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> mag) const override {
    towsim::newton_magnitudes(m_, x, mag);
  }

 private:
  const Model& m_;
  Scratch s_;
  double gh_ = 0.0, t_left_ = std::numeric_limits<double>::infinity();
  std::optional<NewtonMatrix> newton_;
};

// Checks an accepted step; fills status and returns false when the run must stop.
// The top end moves through the water (a vehicle, or a prescribed motion at speed): a towfish that stops
// has lost control. A cable hanging in still water has not.
bool towed(const Model& m) {
  return m.top.type == CableEnd::Type::vehicle ||
         (m.top.type == CableEnd::Type::prescribed && (m.tow.speed > 0.0 || m.tow.kind == TowPointMotion::Kind::table));
}

Eigen::Vector3d joint_velocity_top(const Model& m, double t, const Eigen::VectorXd& x) {
  if (m.top.type == CableEnd::Type::prescribed) return tow_point(m.tow, t).v;
  if (m.top.type != CableEnd::Type::vehicle) return Eigen::Vector3d::Zero();
  const BodyPose p = body_pose(x, m.layout.top.pose);
  return p.R * p.nu.head<3>();
}

// What the checks remember between steps.
struct Watch {
  /// The towfish has been within limits.towfish_depth_error_m of its set point: from then on, leaving that
  /// band is a loss of depth control. Before, it is still on its way there (a straight or arc start).
  bool towfish_depth_reached = false;
};

// The loss of an engine whose bags are empty while it runs.
std::string out_of_fuel(const Vehicle& v) {
  return "out of fuel: the bags are empty (vehicle.fuel.fill " + number_text(v.fuel.initial_fill) + " of volume_m3 " +
         number_text(v.fuel.volume) + " at the start), and the engine stops";
}

bool healthy(const Model& m, double t, const Eigen::VectorXd& x, double drift, Watch& watch, RunStatus& st) {
  if (!x.allFinite())
    for (int i = 0; i < x.size(); ++i)
      if (!std::isfinite(x[i])) {
        st = {RunStatus::Code::diverged, t, state_component(m, i), "state is not finite"};
        return false;
      }
  if (drift > m.sim.drift_limit) {
    std::ostringstream os;
    os << "link length drift " << drift << " exceeds simulation.drift_limit " << m.sim.drift_limit;
    st = {RunStatus::Code::diverged, t, "cable", os.str()};
    return false;
  }
  const Eigen::Vector3d v_top = joint_velocity_top(m, t, x);
  constexpr double kRunawaySpeed = 100.0;  // m/s relative to the tow point: far beyond any towed cable
  for (int j = 1; j <= m.layout.free_joints; ++j)
    if ((x.segment<3>(m.layout.joint(j) + 3) - v_top).squaredNorm() > kRunawaySpeed * kRunawaySpeed) {
      st = {RunStatus::Code::diverged, t, "cable joint " + std::to_string(j), "runaway velocity (> 100 m/s)"};
      return false;
    }
  for (const auto& [slots, name] : {std::pair{&m.layout.top, "tow vehicle"}, std::pair{&m.layout.bottom, "towfish"}})
    if (slots->present() && x.segment<3>(slots->pose + 10).norm() > 50.0) {
      st = {RunStatus::Code::diverged, t, name, "runaway angular rate (> 50 rad/s)"};
      return false;
    }
  // Loss of control: the run stops and says what happened.
  auto lost = [&](const char* who, const std::string& why) {
    st = {RunStatus::Code::lost_control, t, who, why};
    return false;
  };
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  if (m.layout.top.present()) {
    const BodyPose p = body_pose(x, m.layout.top.pose);
    const double roll = euler_zyx(p.R).x();
    const Vehicle& v = m.top.vehicle;
    if (std::abs(roll) > v.roll_limit)
      return lost("tow vehicle", "roll " + number_text(roll * kDeg) + " deg beyond vehicle.limits.roll_deg " +
                                     number_text(v.roll_limit * kDeg));
    if (p.r_o.z() < v.broach_depth)
      return lost("tow vehicle", "broached: hull axis at " + number_text(p.r_o.z()) + " m depth, the hull top out of the water");
    const double top = mast_top_depth(v.mast, p.r_o, p.R);
    if (top > v.mast_top_limit)
      return lost("tow vehicle", "submerged: the mast's top " + number_text(top) +
                                     " m under water, beyond vehicle.limits.mast_top_depth_m " +
                                     number_text(v.mast_top_limit) + " (the engine breathes through the mast)");
    // The bags empty while the shaft turns: the diesel stops, and the flight the run was asked for ends.
    const BodySlots& B = m.layout.top;
    if (v.fuel.volume > 0.0 && x[B.fuel] <= 0.0 && x[B.engine] > 0.0)
      return lost("tow vehicle", out_of_fuel(v));
  }
  if (m.layout.bottom.present()) {
    const BodyPose p = body_pose(x, m.layout.bottom.pose);
    const double roll = euler_zyx(p.R).x();
    if (std::abs(roll) > m.sim.towfish_roll_limit)
      return lost("towfish", "roll " + number_text(roll * kDeg) + " deg beyond limits.towfish_roll_deg " +
                                 number_text(m.sim.towfish_roll_limit * kDeg));
    const double speed = (p.R * p.nu.head<3>() - m.env.current_n).norm();
    if (m.env.fluid_loads && towed(m) && speed < m.sim.towfish_min_speed)
      return lost("towfish", "speed through water " + number_text(speed) + " m/s below limits.towfish_min_speed_m_s " +
                                 number_text(m.sim.towfish_min_speed));
    const TowfishControl& c = m.bottom.towfish.control;
    if (m.env.fluid_loads && towed(m) && c.enabled && c.depth_setpoint > 0.0) {
      const double error = p.r_o.z() - c.depth_setpoint;
      if (std::abs(error) <= m.sim.towfish_depth_error)
        watch.towfish_depth_reached = true;
      else if (watch.towfish_depth_reached)
        return lost("towfish", "lost its depth: " + number_text(p.r_o.z()) + " m, " + number_text(std::abs(error)) +
                                   " m " + (error > 0.0 ? "below" : "above") + " its set point " +
                                   number_text(c.depth_setpoint) + " m, beyond limits.towfish_depth_error_m " +
                                   number_text(m.sim.towfish_depth_error));
    }
  }
  return true;
}

}  // namespace

int TimeHistory::column(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

std::string RunStatus::str() const {
  if (code == Code::ok) return "ok";
  std::ostringstream os;
  os << (code == Code::lost_control ? "lost control" : "diverged") << " at t = " << time << " s in " << component << ": " << reason;
  return os.str();
}

std::string state_component(const Model& m, int i) {
  const StateLayout& L = m.layout;
  if (i >= L.joint_offset && i < L.joint_offset + 6 * L.free_joints)
    return "cable joint " + std::to_string((i - L.joint_offset) / 6 + 1);
  for (const auto& [B, end, name] : {std::tuple{&L.top, &m.top, "tow vehicle"}, std::tuple{&L.bottom, &m.bottom, "towfish"}}) {
    if (!B->present() || i < B->begin || i >= B->end) continue;
    if (i < B->pose + BodySlots::kPoseSize) return name;
    if (i < B->control) {
      const auto& surfaces = end->type == CableEnd::Type::vehicle ? end->vehicle.surfaces : end->towfish.surfaces;
      return std::string(name) + " actuator " + surfaces[(i - B->actuators) / 2].name;
    }
    if (i < B->control + B->controls) return std::string(name) + " controller";
    if (i == B->engine || i == B->engine + 1) return std::string(name) + " engine";
    if (i >= B->tanks && i < B->tanks + B->tank_count) return std::string(name) + " tank " + end->vehicle.tanks[i - B->tanks].name;
    if (i == B->fuel) return std::string(name) + " fuel";
    return std::string(name) + " guidance";
  }
  return "state " + std::to_string(i);
}

RunResult run_simulation(const Model& m, const Eigen::VectorXd& x0, const RunOptions& options) {
  const auto wall0 = std::chrono::steady_clock::now();
  RunResult res;
  // With threads > 1: the recorder's samples on a thread of their own (run/recorder.hpp), and the Jacobian's
  // colours shared out over every thread, the recorder's between its samples (parallel/shared_loop.hpp).
  std::optional<SharedLoop> loop;
  if (options.threads > 1) loop.emplace(options.threads, 1);
  SharedLoop* shared = loop ? &*loop : nullptr;
  CoupledSystem sys(m, shared);
  Recorder rec(m, res.history, shared);
  const int n = m.layout.size;
  Eigen::VectorXd x = x0, x_new(n), f0(n), f1(n), x_out(n);
  const double T = m.sim.duration, dt_out = 1.0 / m.sim.output_rate;
  const double eps = 1e-9 * std::max(1.0, T);
  // Output times: every 1/rate before the end, and the end itself.
  const long n_regular = static_cast<long>(std::floor((T - eps) / dt_out)) + 1, n_out = n_regular + 1;
  long k_out = 0, k_shape = 0;
  auto t_out = [&] { return k_out < n_regular ? static_cast<double>(k_out) * dt_out : T; };
  auto t_shape = [&] { return static_cast<double>(k_shape) * m.sim.shape_interval; };

  // Output at the times in [t, t + h], by Hermite interpolation between the step's ends (in the recorder,
  // on its thread with threads > 1), recorded together.
  std::vector<double> times;
  auto emit = [&](double t, double h) {
    times.clear();
    for (; k_out < n_out && t_out() <= t + h + eps; ++k_out) times.push_back(t_out());
    rec.record({t, h, x, f0, x_new, f1, times});
    while (t_shape() <= std::min(T, t + h) + eps) {
      const double th = h > 0 ? std::clamp((t_shape() - t) / h, 0.0, 1.0) : 1.0;
      hermite(x, f0, x_new, f1, h, th, x_out);
      rec.shape(t_shape(), x_out);
      ++k_shape;
    }
  };

  double t = 0.0, h = std::min(m.sim.step, m.sim.max_step);
  const bool adaptive = m.sim.method == Simulation::Method::dopri5;
  sys.derivative(t, x, f0);
  ++sys.evaluations;
  x_new = x;
  f1 = f0;
  res.max_drift = link_drift(m, t, x);
  Watch watch;
  if (healthy(m, t, x, res.max_drift, watch, res.status)) emit(t, 0.0);
  StepObserver observer(m, t, x);
  Rk4 rk4(n);
  Ros2 ros2(n, m.sim.jacobian_refresh);
  Dopri5 dp(n, m.sim.rel_tol, m.sim.abs_tol);
  Esdirk32 esdirk(n, m.sim.rel_tol, m.sim.abs_tol);
  const bool implicit = m.sim.method == Simulation::Method::esdirk3;
  // The initial state's unstable modes (run/stability.hpp): reported, and resolved by esdirk3's steps,
  // which would damp them at steps of seconds.
  res.stability = linear_stability(m, t, x);
  const double h_max = m.sim.resolve_unstable_modes ? res.stability.step_bound(m.sim.max_step) : m.sim.max_step;
  res.stability_step_bound = h_max;
  // Error-controlled steps end before the vehicle flies past its active waypoint or the end of its turn
  // (run/events.hpp).
  // Error-controlled steps also end on the schedule's breakpoints (run/breakpoints.hpp).
  const std::vector<double> breaks = schedule_breakpoints(m);
  std::size_t k_break = 0;
  auto next_break = [&](double now) {
    while (k_break < breaks.size() && breaks[k_break] <= now + eps) ++k_break;
    return k_break < breaks.size() ? breaks[k_break] : std::numeric_limits<double>::infinity();
  };
  // Error-controlled steps also end about where the fuel runs out, where the run stops ("out of fuel",
  // healthy above): the fuel left over the burn rate at the step's start, at least 1 ms, so that a burn that
  // eases as the step goes cannot shrink the steps toward the crossing.
  constexpr double kFuelStepFloor = 1e-3;
  auto fuel_time_left = [&]() -> double {
    if (!m.layout.top.present() || m.top.vehicle.fuel.volume <= 0.0) return std::numeric_limits<double>::infinity();
    const int k = m.layout.top.fuel;
    return x[k] > 0.0 && f0[k] < 0.0 ? x[k] / -f0[k] : std::numeric_limits<double>::infinity();
  };
  auto fuel_bound = [&]() { return std::max(fuel_time_left(), kFuelStepFloor); };
  if (implicit) h = esdirk.initial_step(sys, t, x, f0, std::min(h_max, T));
  while (res.status.code == RunStatus::Code::ok && t < T - eps) {
    // Bags that empty within the steps' floor (a bag of a trace of fuel) stop the run out of fuel where they
    // empty: error control cannot step across the burn's end on that scale (it underflowed, "diverged").
    if (const double left = fuel_time_left(); (implicit || adaptive) && left < kFuelStepFloor && t + left < T - eps) {
      res.status = {RunStatus::Code::lost_control, t + left, "tow vehicle", out_of_fuel(m.top.vehicle)};
      break;
    }
    double h_step;
    x_new = x;
    const double t_break = implicit || adaptive ? next_break(t) : std::numeric_limits<double>::infinity();
    sys.end_on_breakpoint(t_break);
    if (implicit) {
      // The last step is stretched to end on T rather than leave a sliver (within 10 %), unless it ends on
      // a breakpoint or would pass the largest step.
      double h_try = std::min({h, h_max, guidance_step_bound(m, t, x), t_break - t, fuel_bound()}), h_next = h_try;
      if (h_try >= (T - t) / 1.1 && t_break >= T && T - t <= h_max) h_try = T - t;
      bool accepted = false;
      while (!(accepted = esdirk.try_step(sys, t, x_new, h_try, f0, h_next)) && h_next >= 1e-10 * std::max(1.0, t)) {
        x_new = x;
        h_try = std::min(h_next, T - t);
      }
      if (!accepted) {
        res.status = {RunStatus::Code::diverged, t, "integrator", "step size underflow (error control or Newton failed)"};
        break;
      }
      h_step = h_try;
      sys.derivative(t + h_step, x_new, f1);
      ++sys.evaluations;
      if (h_try < T - t - eps || h_next < h) h = h_next;
    } else if (adaptive) {
      double h_try = std::min({h, m.sim.max_step, T - t, guidance_step_bound(m, t, x), t_break - t, fuel_bound()}),
             h_next = h_try;
      bool accepted = false;
      while (!(accepted = dp.try_step(sys, t, x_new, h_try, h_next)) && h_next >= 1e-10 * std::max(1.0, t)) {
        ++res.rejected;
        h_try = h_next;
      }
      if (!accepted) {
        res.status = {RunStatus::Code::diverged, t, "integrator", "step size underflow (error control failed)"};
        break;
      }
      h_step = h_try;
      f1 = dp.end_derivative();
      if (h_try < T - t - eps || h_next < h) h = h_next;
    } else {
      h_step = std::min(m.sim.step, T - t);
      if (m.sim.method == Simulation::Method::ros2)
        ros2.step(sys, t, x_new, h_step, f0);
      else
        rk4.step(sys, t, x_new, h_step, f0);
      sys.derivative(t + h_step, x_new, f1);
      ++sys.evaluations;
    }
    ++res.steps;
    if (!implicit) res.stats.accept(h_step);
    const double t_new = (T - t - h_step <= eps) ? T : t + h_step;
    const double drift = link_drift(m, t_new, x_new);
    res.max_drift = std::max(res.max_drift, drift);
    if (!healthy(m, t_new, x_new, drift, watch, res.status)) {
      // A loss of control is a state the solution reached (a roll past its limit, a towfish that stopped):
      // the step is as accurate as the others, so its output times are recorded, up to the loss, and the
      // loss. A diverged step's states are not a solution, and are not.
      if (res.status.code == RunStatus::Code::lost_control) {
        emit(t, t_new - t);
        // And the state that lost control, at the time the status names, off the output grid unless it
        // fell on it: the history, its extrema and plots then show the loss itself (a depth past its limit).
        if (times.empty() || times.back() < t_new - eps) {
          times.assign(1, t_new);
          rec.record({t, t_new - t, x, f0, x_new, f1, times});
        }
      }
      break;
    }
    emit(t, t_new - t);
    sys.end_on_breakpoint(std::numeric_limits<double>::infinity());
    const bool on_break = t_new >= t_break - eps;  // f1 was its left limit, for the output above
    const bool switched = observer.after_step(t_new, x_new);  // a discrete guidance change (a waypoint, a turn's end)
    if (switched || on_break) {  // f at the step's end anew
      sys.derivative(t_new, x_new, f1);
      ++sys.evaluations;
      dp.reset();
      // The predictor restarts after a switch, not at a breakpoint: at the 1000 m turn's end (200 links)
      // the restarted predictor left the peak tension 0.56 % high, against 0.05 % with the cubic.
      if (switched) esdirk.restart();
      // At a schedule breakpoint f's slope jumps (the default's turn starts and the rudder is thrown
      // over): the next step starts from the first-step estimate at the new f rather than from the last
      // step's size, which Newton failures and rejections would otherwise halve down to the transient's
      // scale (the coupled default: 9 failed attempts at t = 60 s). Not after a guidance switch: a survey's
      // waypoints are mild kinks, and restarting at each made the 12 trials cases take 31 % more steps.
      if (implicit && on_break && t_new < T - eps)
        h = std::min(h, esdirk.initial_step(sys, t_new, x_new, f1, std::min(h_max, T - t_new)));
    }
    x = x_new;
    f0 = f1;
    t = t_new;
  }
  observer.finish(res.status.code == RunStatus::Code::ok ? t : res.status.time, res.status.name(),
                  res.status.component + ": " + res.status.reason);
  for (const Mode& md : res.stability.unstable) res.events.push_back({0.0, "unstable_mode", md.text()});
  res.events.insert(res.events.end(), observer.events.begin(), observer.events.end());
  rec.finish();
  res.final_state = x;
  res.evaluations = sys.evaluations;
  if (implicit) {
    res.stats = esdirk.stats();
    res.rejected = res.stats.rejected;
  } else {
    res.stats.rejected = res.rejected;
  }
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace towsim
