// What the benchmarks share: a shipped configuration with overrides, a channel of a run, and the fastest
// of several identical runs (the figure least disturbed by other work on the machine).
#pragma once
#include <cstdio>
#include <string>
#include <vector>

#include "towsim/config/load_model.hpp"
#include "towsim/run/run.hpp"
#include "towsim/trim/trim.hpp"

namespace towsim::bench {

inline Model load(const std::string& rel, std::vector<std::string> sets) {
  return config::load_model_file(std::string(TOWSIM_SOURCE_DIR) + "/configs/" + rel, sets);
}

inline const std::vector<double>& col(const RunResult& r, const char* n) {
  return r.history.columns[r.history.column(n)];
}

/// "2041x real time", or "no speed figure" for a run that did not end ok: a step that diverges, or a run
/// that lost control, gives no figure (its wall time covers only the part it simulated).
inline std::string speed_figure(const RunResult& r, const Model& m) {
  if (r.status.code != RunStatus::Code::ok) return "no speed figure";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.0fx real time", m.sim.duration / r.wall_seconds);
  return buf;
}

inline RunResult best_of(const Model& m, int repeats, int threads = 1) {
  RunResult best;
  RunOptions options;
  options.threads = threads;
  for (int i = 0; i < repeats; ++i) {
    RunResult r = run_simulation(m, initial_state(m), options);
    if (i == 0 || r.wall_seconds < best.wall_seconds) best = std::move(r);
  }
  return best;
}

}  // namespace towsim::bench
