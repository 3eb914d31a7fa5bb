#include "towsim/config/estimate.hpp"

#include <cmath>
#include <cstdio>

namespace towsim::config {

namespace {
// Wall time of one step, per cable link and per 6-DOF body (tow vehicle, towfish), and the typical step
// of the error-controlled methods, by method: a rough guide for messages, not a promise. Fitted
// 2026-12-18 on `towsim run` of configs/default.yaml, prescribed.yaml, bench/turn-1000m.yaml,
// figure8.yaml and survey.yaml (release build, 2-core development machine); esdirk3's costs refitted
// 2026-12-25 on the same runs (its steps had become 2.5 times cheaper), which it estimates within 0.5x to
// 1.5x (docs/exit-codes.md, "Size estimates"). ROS2 has RK4's costs: its two evaluations and drag solve
// cost about RK4's four.
struct StepCost {
  double per_link, per_body;  ///< [s] per step
  double typical_step;        ///< [s] error-controlled steps with a body (0: fixed step)
  double typical_step_free;   ///< [s] without one (0: max_step_s)
};
StepCost step_cost(Simulation::Method method) {
  switch (method) {
    case Simulation::Method::esdirk3: return {1.0e-6, 8.4e-5, 1.4, 0.0};
    case Simulation::Method::dopri5: return {4.2e-7, 1.0e-5, 0.06, 0.08};
    case Simulation::Method::rk4:
    case Simulation::Method::ros2: break;
  }
  return {2.4e-7, 6.0e-6, 0.0, 0.0};
}
// Recorded channels per output time: 15 fixed, 2 per control surface, link drift; the tow vehicle's 17
// and one per tank.
double channels(const Model& m) {
  const BodySlots& top = m.layout.top;
  return 16.0 + 2.0 * (top.surfaces + m.layout.bottom.surfaces) + (top.present() ? 17.0 + top.tank_count : 0.0);
}
}  // namespace

RunEstimate estimate_run(const Model& m) {
  RunEstimate e;
  const double T = m.sim.duration;
  const StepCost c = step_cost(m.sim.method);
  const int bodies = (m.layout.top.present() ? 1 : 0) + (m.layout.bottom.present() ? 1 : 0);
  double h = std::min(m.sim.step, m.sim.max_step);
  if (m.sim.adaptive()) {
    const double typical = bodies > 0 ? c.typical_step : c.typical_step_free;
    h = typical > 0.0 ? std::min(typical, m.sim.max_step) : m.sim.max_step;
  }
  e.adaptive = m.sim.adaptive();
  e.steps = std::ceil(T / h);
  e.samples = std::floor(T * m.sim.output_rate) + 2.0;
  e.shape_samples = std::floor(T / m.sim.shape_interval) + 1.0;
  const double joints = m.layout.links + 1.0;
  e.bytes = 8.0 * (e.samples * channels(m) + e.shape_samples * joints * 3.0);
  e.seconds = e.steps * (std::max(1, m.layout.links) * c.per_link + bodies * c.per_body);
  return e;
}

std::string human_bytes(double b) {
  char buf[64];
  if (!std::isfinite(b)) return "unbounded";
  if (b < 1e3) std::snprintf(buf, sizeof buf, "%.0f B", b);
  else if (b < 1e6) std::snprintf(buf, sizeof buf, "%.1f kB", b / 1e3);
  else if (b < 1e9) std::snprintf(buf, sizeof buf, "%.1f MB", b / 1e6);
  else if (b < 1e12) std::snprintf(buf, sizeof buf, "%.1f GB", b / 1e9);
  else std::snprintf(buf, sizeof buf, "%.3g TB", b / 1e12);
  return buf;
}

std::string human_seconds(double s) {
  char buf[64];
  if (!std::isfinite(s)) return "unbounded";
  if (s < 10) std::snprintf(buf, sizeof buf, "%.2g s", s);
  else if (s < 120) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 7200) std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  else if (s < 3 * 86400) std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  else std::snprintf(buf, sizeof buf, "%.3g days", s / 86400);
  return buf;
}

std::string RunEstimate::str() const {
  char buf[200];
  std::snprintf(buf, sizeof buf, "%.3g steps, %.3g output times, %.3g shape snapshots, %s of histories", steps,
                samples, shape_samples, human_bytes(bytes).c_str());
  return std::string(buf) + ", about " + human_seconds(seconds) + " on one core";
}

void check_run_limits(const RunEstimate& e, const RunLimits& l, const std::string& what) {
  std::string why;
  char buf[160];
  if (!(e.steps <= l.max_steps)) {
    std::snprintf(buf, sizeof buf, "%.3g integration steps (limit %.3g; simulation.duration_s / simulation.%s)",
                  e.steps, l.max_steps, e.adaptive ? "max_step_s" : "step_s");
    why = buf;
  } else if (!(e.bytes <= l.max_bytes)) {
    why = human_bytes(e.bytes) + " of histories and shapes (limit " + human_bytes(l.max_bytes) +
          "; output.rate_hz, output.shape_interval_s)";
  }
  if (!why.empty())
    throw LimitError(what + " is too large: " + why + ". Estimate: " + e.str() +
                     ". Check the configuration, or pass --allow-large to run it anyway");
}

}  // namespace towsim::config
