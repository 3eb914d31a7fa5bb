#include "towsim/config/estimate.hpp"

#include <cmath>
#include <cstdio>

namespace towsim::config {

namespace {
// Wall time per integration step and cable link, measured on the default case (RK4/ROS2, 2-core
// development machine, release build): a rough guide for messages, not a promise.
constexpr double kSecondsPerStepLink = 1.5e-7;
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
  const double h = m.sim.adaptive() ? m.sim.max_step : std::min(m.sim.step, m.sim.max_step);
  e.steps = std::ceil(T / h);
  e.samples = std::floor(T * m.sim.output_rate) + 2.0;
  e.shape_samples = std::floor(T / m.sim.shape_interval) + 1.0;
  const double joints = m.layout.links + 1.0;
  e.bytes = 8.0 * (e.samples * channels(m) + e.shape_samples * joints * 3.0);
  e.seconds = e.steps * std::max(1, m.layout.links) * kSecondsPerStepLink;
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
    std::snprintf(buf, sizeof buf, "%.3g integration steps (limit %.3g; simulation.duration_s / simulation.step_s)",
                  e.steps, l.max_steps);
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
