#include "towsim/io/run_output.hpp"

#include <ctime>

#include "towsim/io/h5_file.hpp"
#include "towsim/run/summary.hpp"

namespace towsim::io {

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void write_events(H5File& f, const std::string& group, const std::vector<Event>& events) {
  std::vector<double> t;
  std::vector<std::string> kind, detail;
  for (const Event& e : events) {
    t.push_back(e.time);
    kind.push_back(e.kind);
    detail.push_back(e.detail);
  }
  f.write(group + "/time", t, {t.size()}, "s");
  f.write_strings(group + "/kind", kind);
  f.write_strings(group + "/detail", detail);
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
  if (!r.events.empty()) write_events(f, "/events", r.events);
  const CaseSummary s = summarize(m, r);
  for (std::size_t q = 0; q < summary_quantities().size(); ++q)
    f.write("/summary/" + summary_quantities()[q].name, std::vector<double>{s.values[q]}, {}, summary_quantities()[q].units);
  if (m.top.type == CableEnd::Type::vehicle && m.top.vehicle.guidance.mode == Guidance::Mode::waypoints) {
    const auto& w = m.top.vehicle.guidance.waypoints;
    std::vector<double> x, y;
    std::vector<long long> turn;
    for (const Waypoint& p : w) {
      x.push_back(p.x);
      y.push_back(p.y);
      turn.push_back(p.turn);
    }
    f.write("/waypoints/x", x, {w.size()}, "m");
    f.write("/waypoints/y", y, {w.size()}, "m");
    f.write("/waypoints/turn", turn, {w.size()}, "1");
    f.set_attr("/waypoints", "pattern", m.top.vehicle.guidance.pattern);
  }
  f.commit(path);
}

}  // namespace towsim::io
