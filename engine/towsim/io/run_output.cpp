#include "towsim/io/run_output.hpp"

#include <ctime>

#include "towsim/io/h5_file.hpp"

namespace towsim::io {

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void write_run(const std::string& path, const Model& m, const RunResult& r) {
  // Built in memory, then written with every write checked (WriteError on a full disk; no partial file).
  H5File f = H5File::create_in_memory(path);
  f.set_attr("/", "program", std::string("towsim"));
  f.set_attr("/", "version", std::string(TOWSIM_VERSION));
  f.set_attr("/", "git_commit", std::string(TOWSIM_GIT_COMMIT));
  f.set_attr("/", "model", m.name);
  f.set_attr("/", "created_utc", utc_now());
  f.set_attr("/", "status", r.status.name());
  f.set_attr("/", "status_reason", r.status.reason);
  f.set_attr("/", "status_component", r.status.component);
  f.set_attr("/", "status_time_s", r.status.time);
  f.set_attr("/", "steps", static_cast<long long>(r.steps));
  f.set_attr("/", "evaluations", static_cast<long long>(r.evaluations));
  f.set_attr("/", "wall_s", r.wall_seconds);
  f.set_attr("/", "max_link_drift", r.max_drift);
  const StepStats& st = r.stats;
  f.set_attr("/", "steps_accepted", static_cast<long long>(st.accepted));
  f.set_attr("/", "steps_rejected", static_cast<long long>(st.rejected));
  f.set_attr("/", "newton_failures", static_cast<long long>(st.newton_failures));
  f.set_attr("/", "newton_iterations", static_cast<long long>(st.newton_iterations));
  f.set_attr("/", "jacobians", static_cast<long long>(st.jacobians));
  f.set_attr("/", "factorizations", static_cast<long long>(st.factorizations));
  f.set_attr("/", "step_min_s", st.min_step);
  f.set_attr("/", "step_max_s", st.max_step);
  f.write_strings("/config", {m.config_text});

  const TimeHistory& h = r.history;
  const std::size_t n = h.samples();
  f.write("/time", h.columns[0], {n}, "s");
  for (std::size_t c = 1; c < h.names.size(); ++c) {
    const std::string p = "/history/" + h.names[c];
    f.write(p, h.columns[c], {n}, h.units[c]);
    f.attach_scale(p, 0, "/time", "time");
  }
  const std::size_t ns = h.shape_time.size(), nj = static_cast<std::size_t>(m.layout.links) + 1;
  if (ns > 0) {
    f.write("/shapes/time", h.shape_time, {ns}, "s");
    std::vector<long long> joints(nj);
    for (std::size_t j = 0; j < nj; ++j) joints[j] = static_cast<long long>(j);
    f.write("/shapes/joint", joints, {nj}, "1");
    f.write("/shapes/position", h.shapes, {ns, nj, 3}, "m");
    f.attach_scale("/shapes/position", 0, "/shapes/time", "time");
    f.attach_scale("/shapes/position", 1, "/shapes/joint", "joint");
  }
  f.commit(path);
}

}  // namespace towsim::io
