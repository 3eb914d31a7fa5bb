#include "towsim/run/run.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include "towsim/coupling/derivative.hpp"
#include "towsim/integrate/ode.hpp"
#include "towsim/physics/rigid_body.hpp"
#include "towsim/physics/tow_point.hpp"

namespace towsim {

namespace {

class CoupledSystem : public OdeSystem {
 public:
  explicit CoupledSystem(const Model& m) : m_(m), s_(m) {}
  int size() const override { return m_.layout.size; }
  void derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot) override {
    calc_derivative(m_, t, x, s_, xdot);
  }
  void project(double t, Eigen::Ref<Eigen::VectorXd> x) override { project_state(m_, t, x); }
  void prepare_solve(double t, const Eigen::Ref<const Eigen::VectorXd>& x, double gh) override {
    gh_ = gh;
    prepare_drag_solve(m_, t, x, gh, s_);
  }
  void solve(Eigen::Ref<Eigen::VectorXd> rhs) override { apply_drag_solve(m_, s_, gh_, rhs); }
  Scratch& scratch() { return s_; }

 private:
  const Model& m_;
  Scratch s_;
  double gh_ = 0.0;
};

// Channels recorded at every output time, computed from a derivative evaluation at that state.
class Recorder {
 public:
  Recorder(const Model& m, TimeHistory& h) : m_(m), h_(h), xdot_(m.layout.size) {
    add("time", "s");
    add("tension_top", "N");
    add("tension_bottom", "N");
    for (const char* c : {"tow_x", "tow_y", "tow_z", "end_x", "end_y", "end_z"}) add(c, "m");
    add("depth", "m");
    add("layback", "m");
    for (const char* c : {"roll", "pitch", "yaw"}) add(c, "rad");
    add("speed_through_water", "m/s");
    if (m.layout.towfish_offset >= 0)
      for (const auto& s : m.end.towfish.surfaces) {
        add("deflection_" + s.name, "rad");
        add("command_" + s.name, "rad");
      }
    add("link_drift", "1");
  }

  void record(double t, const Eigen::VectorXd& x, Scratch& s, double drift) {
    calc_derivative(m_, t, x, s, xdot_);
    const TowPointState tp = tow_point(m_.tow, t);
    const int N = m_.layout.links;
    const Eigen::Vector3d r_end = joint_position(m_, t, x, N);
    Eigen::Vector3d p_end = r_end, v_end = Eigen::Vector3d::Zero(), euler = Eigen::Vector3d::Zero();
    const int o = m_.layout.towfish_offset;
    if (o >= 0) {
      p_end = x.segment<3>(o);
      euler = euler_zyx(s.R_nb);
      v_end = s.R_nb * x.segment<3>(o + 7);
    } else if (m_.layout.free_joints == N) {
      v_end = x.segment<3>(m_.layout.joint(N) + 3);
    }
    Eigen::Vector3d horiz = r_end - tp.p;
    horiz.z() = 0.0;
    std::size_t c = 0;
    for (double v : {t, s.tow_force_n.norm(), s.end_force_n.norm(), tp.p.x(), tp.p.y(), tp.p.z(), p_end.x(),
                     p_end.y(), p_end.z(), p_end.z(), horiz.norm(), euler.x(), euler.y(), euler.z(),
                     (v_end - m_.env.current_n).norm()})
      h_.columns[c++].push_back(v);
    if (o >= 0)
      for (int i = 0; i < m_.layout.surfaces; ++i) {
        h_.columns[c++].push_back(x[m_.layout.actuator(i)]);
        h_.columns[c++].push_back(s.surface_command[i]);
      }
    h_.columns[c++].push_back(drift);
  }

  void shape(double t, const Eigen::VectorXd& x) {
    h_.shape_time.push_back(t);
    for (int j = 0; j <= m_.layout.links; ++j) {
      const Eigen::Vector3d r = joint_position(m_, t, x, j);
      h_.shapes.insert(h_.shapes.end(), {r.x(), r.y(), r.z()});
    }
  }

 private:
  const Model& m_;
  TimeHistory& h_;
  Eigen::VectorXd xdot_;
  void add(const std::string& n, const std::string& u) {
    h_.names.push_back(n);
    h_.units.push_back(u);
    h_.columns.emplace_back();
  }
};

// Checks an accepted step; fills status and returns false when the run must stop.
bool healthy(const Model& m, double t, const Eigen::VectorXd& x, double drift, RunStatus& st) {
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
  const Eigen::Vector3d v_tow = tow_point(m.tow, t).v;
  constexpr double kRunawaySpeed = 100.0;  // m/s relative to the tow point: far beyond any towed cable
  for (int j = 1; j <= m.layout.free_joints; ++j)
    if ((x.segment<3>(m.layout.joint(j) + 3) - v_tow).squaredNorm() > kRunawaySpeed * kRunawaySpeed) {
      st = {RunStatus::Code::diverged, t, "cable joint " + std::to_string(j), "runaway velocity (> 100 m/s)"};
      return false;
    }
  if (m.layout.towfish_offset >= 0 && x.segment<3>(m.layout.towfish_offset + 10).norm() > 50.0) {
    st = {RunStatus::Code::diverged, t, "towfish", "runaway angular rate (> 50 rad/s)"};
    return false;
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
  os << "diverged at t = " << time << " s in " << component << ": " << reason;
  return os.str();
}

std::string state_component(const Model& m, int i) {
  const StateLayout& L = m.layout;
  if (i < L.joint_offset + 6 * L.free_joints) return "cable joint " + std::to_string((i - L.joint_offset) / 6 + 1);
  if (L.towfish_offset >= 0 && i < L.towfish_offset + StateLayout::kTowfishSize) return "towfish";
  if (i < L.control_offset) return "actuator " + m.end.towfish.surfaces[(i - L.actuator_offset) / 2].name;
  return "towfish controller";
}

RunResult run_simulation(const Model& m, const Eigen::VectorXd& x0) {
  const auto wall0 = std::chrono::steady_clock::now();
  RunResult res;
  CoupledSystem sys(m);
  Recorder rec(m, res.history);
  Scratch rec_scratch(m);  // the recorder's own, so the stepper's scratch keeps the last step's state
  const int n = m.layout.size;
  Eigen::VectorXd x = x0, x_new(n), f0(n), f1(n), x_out(n);
  const double T = m.sim.duration, dt_out = 1.0 / m.sim.output_rate;
  const double eps = 1e-9 * std::max(1.0, T);
  // Output times: every 1/rate before the end, and the end itself.
  const long n_regular = static_cast<long>(std::floor((T - eps) / dt_out)) + 1, n_out = n_regular + 1;
  long k_out = 0, k_shape = 0;
  auto t_out = [&] { return k_out < n_regular ? static_cast<double>(k_out) * dt_out : T; };
  auto t_shape = [&] { return static_cast<double>(k_shape) * m.sim.shape_interval; };

  // Output at the times in [t, t + h], by Hermite interpolation between the step's ends.
  auto emit = [&](double t, double h) {
    while (k_out < n_out && t_out() <= t + h + eps) {
      const double th = h > 0 ? std::clamp((t_out() - t) / h, 0.0, 1.0) : 1.0;
      hermite(x, f0, x_new, f1, h, th, x_out);
      rec.record(t_out(), x_out, rec_scratch, link_drift(m, t_out(), x_out));
      ++k_out;
    }
    while (t_shape() <= std::min(T, t + h) + eps) {
      const double th = h > 0 ? std::clamp((t_shape() - t) / h, 0.0, 1.0) : 1.0;
      hermite(x, f0, x_new, f1, h, th, x_out);
      rec.shape(t_shape(), x_out);
      ++k_shape;
    }
  };

  double t = 0.0, h = std::min(m.sim.step, m.sim.max_step);
  sys.derivative(t, x, f0);
  ++sys.evaluations;
  x_new = x;
  f1 = f0;
  res.max_drift = link_drift(m, t, x);
  if (healthy(m, t, x, res.max_drift, res.status)) emit(t, 0.0);
  Rk4 rk4(n);
  Ros2 ros2(n, m.sim.jacobian_refresh);
  Dopri5 dp(n, m.sim.rel_tol, m.sim.abs_tol);
  const bool adaptive = m.sim.method == Simulation::Method::dopri5;
  while (res.status.code == RunStatus::Code::ok && t < T - eps) {
    double h_step;
    x_new = x;
    if (adaptive) {
      double h_try = std::min({h, m.sim.max_step, T - t}), h_next = h_try;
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
    const double t_new = (T - t - h_step <= eps) ? T : t + h_step;
    const double drift = link_drift(m, t_new, x_new);
    res.max_drift = std::max(res.max_drift, drift);
    if (!healthy(m, t_new, x_new, drift, res.status)) break;
    emit(t, t_new - t);
    x = x_new;
    f0 = f1;
    t = t_new;
  }
  res.final_state = x;
  res.evaluations = sys.evaluations;
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace towsim
