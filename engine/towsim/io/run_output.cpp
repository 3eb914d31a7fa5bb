#include "towsim/io/run_output.hpp"

#include <ctime>

#include "towsim/io/cf.hpp"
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

void write_run(const std::string& path, const Model& m, const RunResult& r, const std::string& command) {
  // Built in memory, then written with every write checked (WriteError on a full disk; no partial file).
  H5File f = H5File::create_in_memory(path);
  write_provenance(f, "towsim run of " + m.name, command);
  f.set_attr("/", "model", m.name);
  f.set_attr("/", "status", std::string(r.status.name()));
  f.set_attr("/", "status_reason", r.status.reason);
  f.set_attr("/", "status_component", r.status.component);
  f.set_attr("/", "status_time_s", r.status.time);
  f.set_attr("/", "steps", static_cast<long long>(r.steps));
  f.set_attr("/", "evaluations", static_cast<long long>(r.evaluations));
  f.set_attr("/", "wall_s", r.wall_seconds);
  f.set_attr("/", "max_link_drift", r.max_drift);
  f.write_string("/config", m.config_text);
  set_long_name(f, "/config", "resolved run configuration (YAML)");

  // Time histories: one variable per channel on the group's own `time` coordinate.
  const TimeHistory& h = r.history;
  const std::size_t n = h.samples();
  write_time_coordinate(f, "/history", h.columns[0], long_name("time"));
  for (std::size_t c = 1; c < h.names.size(); ++c) {
    const std::string p = "/history/" + h.names[c];
    f.write(p, h.columns[c], {n}, h.units[c]);
    set_long_name(f, p, long_name(h.names[c]));
    attach_dims(f, p, "/history", {"time"});
  }

  // Cable shapes: joint positions at the snapshot times, one variable per NED axis.
  const std::size_t ns = h.shape_time.size(), nj = static_cast<std::size_t>(m.layout.links) + 1;
  if (ns == 0) {
    f.commit(path);
    return;
  }
  write_time_coordinate(f, "/shapes", h.shape_time, "time of the cable shape snapshot");
  std::vector<long long> joints(nj);
  for (std::size_t j = 0; j < nj; ++j) joints[j] = static_cast<long long>(j);
  write_coordinate(f, "/shapes", "joint", joints, "1", "cable joint index (0 at the tow point, N at the lower end)");
  const char* axes[3] = {"north", "east", "down"};
  for (std::size_t a = 0; a < 3; ++a) {
    std::vector<double> pos(ns * nj);
    for (std::size_t k = 0; k < ns * nj; ++k) pos[k] = h.shapes[3 * k + a];
    const std::string p = std::string("/shapes/") + axes[a];
    f.write(p, pos, {ns, nj}, "m");
    set_long_name(f, p, std::string("cable joint position, ") + axes[a] + " (NED)");
    attach_dims(f, p, "/shapes", {"time", "joint"});
  }
  f.commit(path);
}

}  // namespace towsim::io
