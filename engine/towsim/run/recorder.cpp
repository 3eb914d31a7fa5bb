#include "towsim/run/recorder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "towsim/coupling/derivative.hpp"
#include "towsim/coupling/end.hpp"
#include "towsim/physics/rigid_body.hpp"

namespace towsim {

// What a channel reads at one output time.
struct Sample {
  const Model& m;
  double t;
  const Eigen::VectorXd& x;
  const Scratch& s;
  double drift;
  Phase phase;
  int turn;  ///< the turn a turn or transition sample belongs to (1, 2, ...), 0 in level flight
  Eigen::Vector3d rmv_euler;  ///< roll, pitch, yaw of the tow vehicle [rad], 0 if absent
};

Recorder::Recorder(const Model& m, TimeHistory& h, SharedLoop* loop)
    : m_(m), h_(h), phases_(m.phases), s_(m), xdot_(m.layout.size), x_(m.layout.size) {
  const bool fish = m.layout.bottom.present();
  const bool veh = m.top.type == CableEnd::Type::vehicle;
  // Where the towfish channels come from: the towfish's own body; a docked towfish, carried at the
  // vehicle's tow point with its axes; the cable's last joint (no end body, or a sphere); or nothing at all
  // (a vehicle alone, untowed: NaN, not the zeros of an end that is not there).
  enum class End { fish, docked, joint, none };
  const End end = fish ? End::fish : m.docked ? End::docked : m.cable.link_length.empty() ? End::none : End::joint;
  const Eigen::Vector3d dock_b = m.docked ? Eigen::Vector3d(m.top.vehicle.tow_point_b - m.bottom.towfish.tow_point_b)
                                          : Eigen::Vector3d::Zero();
  const auto end_r = [end, dock_b](const Sample& q) -> Eigen::Vector3d {
    switch (end) {
      case End::fish: return q.s.bottom.pose.r_o;
      case End::docked: return q.s.top.pose.r_o + q.s.top.pose.R * dock_b;
      case End::joint: return q.s.bottom.r;
      case End::none: break;
    }
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  };
  const auto end_v = [end, dock_b](const Sample& q) -> Eigen::Vector3d {
    const BodyPose& top = q.s.top.pose;
    switch (end) {
      case End::fish: return q.s.bottom.pose.R * q.s.bottom.pose.nu.head<3>();
      case End::docked: return top.R * (top.nu.head<3>() + top.nu.tail<3>().cross(dock_b));
      case End::joint: return q.s.bottom.v;
      case End::none: break;
    }
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  };
  add("time", "s", [](const Sample& q) { return q.t; });
  add("phase", "1", [](const Sample& q) { return static_cast<double>(q.phase); });
  add("turn", "1", [](const Sample& q) { return static_cast<double>(q.turn); });
  add("tension_top", "N", [](const Sample& q) { return q.s.tow_force_n.norm(); });
  add("tension_bottom", "N", [](const Sample& q) { return q.s.end_force_n.norm(); });
  // The smallest link tension, signed: the rigid links carry compression, which a real cable cannot (it
  // goes slack). Negative values mark where the model leaves its validity. NaN without links.
  add("tension_link_min", "N", [](const Sample& q) {
    const int n = q.m.layout.links;
    return n > 0 ? *std::min_element(q.s.tension.begin(), q.s.tension.begin() + n) : std::numeric_limits<double>::quiet_NaN();
  });
  for (int i = 0; i < 3; ++i)
    add(std::string("tow_") + "xyz"[i], "m", [i](const Sample& q) { return q.s.top.r[i]; });
  for (int i = 0; i < 3; ++i)
    add(std::string("end_") + "xyz"[i], "m", [i, end_r](const Sample& q) { return end_r(q)[i]; });
  add("depth", "m", [end_r](const Sample& q) { return end_r(q).z(); });
  add("layback", "m", [end_r](const Sample& q) {
    Eigen::Vector3d d = end_r(q) - q.s.top.r;
    d.z() = 0.0;
    return d.norm();
  });
  // Attitude: the towfish's own, the vehicle's when docked (axes aligned), 0 at a cable's last joint or
  // sphere (no attitude to record), NaN for a vehicle alone.
  for (int i = 0; i < 3; ++i)
    add(std::string(i == 0 ? "roll" : i == 1 ? "pitch" : "yaw"), "rad", [i, end](const Sample& q) {
      switch (end) {
        case End::fish: return euler_zyx(q.s.bottom.pose.R)[i];
        case End::docked: return q.rmv_euler[i];
        case End::joint: return 0.0;
        case End::none: break;
      }
      return std::numeric_limits<double>::quiet_NaN();
    });
  add("speed_through_water", "m/s", [end_v](const Sample& q) { return (end_v(q) - q.m.env.current_n).norm(); });
  if (fish)
    for (int i = 0; i < m.layout.bottom.surfaces; ++i) {
      const std::string& n = m.bottom.towfish.surfaces[i].name;
      add("deflection_" + n, "rad", [i](const Sample& q) { return q.s.bottom_out.deflection[i]; });
      add("command_" + n, "rad", [i](const Sample& q) { return q.s.bottom_out.command[i]; });
    }
  add("link_drift", "1", [](const Sample& q) { return q.drift; });
  // The tow vehicle.
  auto veh_add = [&](const std::string& n, const std::string& u, std::function<double(const Sample&)> f) {
    if (veh) add(n, u, std::move(f));
  };
  veh_add("rmv_x", "m", [](const Sample& q) { return q.s.top.pose.r_o.x(); });
  veh_add("rmv_y", "m", [](const Sample& q) { return q.s.top.pose.r_o.y(); });
  veh_add("rmv_depth", "m", [](const Sample& q) { return q.s.top.pose.r_o.z(); });
  for (int i = 0; i < 3; ++i)
    veh_add(std::string("rmv_") + (i == 0 ? "roll" : i == 1 ? "pitch" : "yaw"), "rad",
            [i](const Sample& q) { return q.rmv_euler[i]; });
  veh_add("rmv_speed", "m/s", [](const Sample& q) {
    return (q.s.top.pose.nu.head<3>() - q.s.top.pose.R.transpose() * q.m.env.current_n).norm();
  });
  veh_add("rmv_engine_rpm", "rpm", [](const Sample& q) { return q.s.top_out.propulsion.engine_rpm; });
  veh_add("rmv_rack", "1", [](const Sample& q) { return q.s.top_out.propulsion.rack; });
  veh_add("rmv_power", "W", [](const Sample& q) { return q.s.top_out.propulsion.engine_power; });
  veh_add("rmv_power_limited", "1", [](const Sample& q) { return q.s.top_out.propulsion.limited ? 1.0 : 0.0; });
  veh_add("rmv_thrust", "N", [](const Sample& q) { return q.s.top_out.propulsion.effective_thrust; });
  veh_add("rmv_mast_immersion", "m", [](const Sample& q) { return q.s.top_out.mast.immersion; });
  veh_add("rmv_heading_command", "rad", [](const Sample& q) { return q.x[q.m.layout.top.guidance]; });
  veh_add("rmv_waypoint", "1", [](const Sample& q) { return q.x[q.m.layout.top.guidance + 2]; });
  veh_add("rmv_cross_track", "m", [](const Sample& q) { return q.s.top_out.control.guidance.cross_track; });
  veh_add("rmv_mass", "kg", [](const Sample& q) { return q.s.top_out.mass.mass; });
  veh_add("rmv_bg", "m", [](const Sample& q) { return q.s.top_out.mass.cg_b.z(); });
  veh_add("rmv_fuel_fill", "1", [](const Sample& q) { return q.x[q.m.layout.top.fuel]; });
  if (veh) {
    const Vehicle& v = m.top.vehicle;
    for (int i = 0; i < v.surface_count(); ++i) {
      add("rmv_deflection_" + v.surfaces[i].name, "rad", [i](const Sample& q) { return q.s.top_out.deflection[i]; });
      add("rmv_command_" + v.surfaces[i].name, "rad", [i](const Sample& q) { return q.s.top_out.command[i]; });
    }
    for (int i = 0; i < m.layout.top.tank_count; ++i)
      add("rmv_tank_" + v.tanks[i].name, "m^3", [i](const Sample& q) { return q.x[q.m.layout.top.tanks + i]; });
  }
  if (loop && loop->members() > 1) {
    loop_ = loop;
    loop_->on_start(1, [this] {
      { std::lock_guard<std::mutex> lock(mu_); }  // the recorder's thread is waiting, or sees the loop before it waits
      cv_.notify_all();
    });
    worker_ = std::thread([this] { serve(); });
  }
}

void Recorder::add(const std::string& n, const std::string& u, std::function<double(const Sample&)> f) {
  h_.names.push_back(n);
  h_.units.push_back(u);
  h_.columns.emplace_back();
  fn_.push_back(std::move(f));
}

void Recorder::compute(const OutputSpan& span, bool assist) {
  const std::size_t base = h_.samples(), count = span.times.size();
  for (auto& c : h_.columns) c.resize(base + count);
  const Eigen::Vector3d none = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < count; ++i) {
    if (assist && loop_->pending(1)) loop_->assist(1);  // the run waits for the loop; the samples can wait
    const double t = span.times[i];
    const double theta = span.h > 0 ? std::clamp((t - span.t) / span.h, 0.0, 1.0) : 1.0;
    hermite(span.x0, span.f0, span.x1, span.f1, span.h, theta, x_);
    const double drift = link_drift(m_, t, x_);
    const Phase phase = phases_.phase(t, turn_state(m_, t, x_));  // in time order: the tracker has a memory
    calc_derivative(m_, t, x_, s_, xdot_);
    const Sample q{m_, t, x_, s_, drift, phase, phase == Phase::level ? 0 : phases_.turn_number(),
                   m_.top.type == CableEnd::Type::vehicle ? euler_zyx(s_.top.pose.R) : none};
    for (std::size_t c = 0; c < fn_.size(); ++c) h_.columns[c][base + i] = fn_[c](q);
  }
}

void Recorder::record(const OutputSpan& span) {
  if (span.times.empty()) return;
  if (!worker_.joinable()) {
    compute(span);
    return;
  }
  Copy batch;
  {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait(lock, [&] { return queue_.size() < kMaxQueued || error_; });
    if (error_) return;  // finish() rethrows it
    if (!spare_.empty()) {
      batch = std::move(spare_.back());
      spare_.pop_back();
    }
  }
  batch.t = span.t;
  batch.h = span.h;
  batch.x0 = span.x0;
  batch.f0 = span.f0;
  batch.x1 = span.x1;
  batch.f1 = span.f1;
  batch.times = span.times;
  {
    std::lock_guard<std::mutex> lock(mu_);
    queue_.push_back(std::move(batch));
  }
  cv_.notify_all();
}

void Recorder::serve() {
  for (;;) {
    Copy batch;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [&] { return !queue_.empty() || closed_ || loop_->pending(1); });
      if (loop_->pending(1)) {
        lock.unlock();
        loop_->assist(1);
        continue;
      }
      if (queue_.empty()) return;
      batch = std::move(queue_.front());
      queue_.pop_front();
    }
    try {
      compute(batch.span(), true);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu_);
      error_ = std::current_exception();
      queue_.clear();
      cv_.notify_all();
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mu_);
      spare_.push_back(std::move(batch));
    }
    cv_.notify_all();
  }
}

void Recorder::finish() {
  if (worker_.joinable()) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      closed_ = true;
    }
    cv_.notify_all();
    worker_.join();
  }
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

Recorder::~Recorder() {
  if (!worker_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mu_);
    closed_ = true;
    queue_.clear();  // unwinding: what is left is not wanted
  }
  cv_.notify_all();
  worker_.join();
}

void Recorder::shape(double t, const Eigen::VectorXd& x) {
  h_.shape_time.push_back(t);
  for (int j = 0; j <= m_.layout.links; ++j) {
    const Eigen::Vector3d r = joint_position(m_, t, x, j);
    h_.shapes.insert(h_.shapes.end(), {r.x(), r.y(), r.z()});
  }
}

}  // namespace towsim
