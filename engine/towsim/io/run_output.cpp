#include "towsim/io/run_output.hpp"

#include <ctime>
#include <filesystem>

#include "towsim/io/cf.hpp"
#include "towsim/io/h5_file.hpp"
#include "towsim/run/summary.hpp"

namespace towsim::io {

std::string run_file_at(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return "";
  try {
    const H5File f = H5File::open_read(path);
    if (f.has_attr("/", "study") || !f.exists("/summary") || !f.has_attr("/", "status")) return "";
    return "a run of the model '" + (f.has_attr("/", "model") ? f.attr_string("/", "model") : std::string("?")) + "'";
  } catch (const std::exception&) {
    return "";  // (not an HDF5 file of towsim's)
  }
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

namespace {

std::vector<long long> index_coordinate(std::size_t n) {
  std::vector<long long> k(n);
  for (std::size_t i = 0; i < n; ++i) k[i] = static_cast<long long>(i);
  return k;
}

// The Table 1 quantities as scalars, and a waypoint mode's list on its own `waypoint` dimension.
void write_summary_and_waypoints(H5File& f, const Model& m, const RunResult& r) {
  const CaseSummary s = summarize(m, r);
  for (std::size_t q = 0; q < summary_quantities().size(); ++q) {
    const std::string p = "/summary/" + summary_quantities()[q].name;
    f.write(p, std::vector<double>{s.values[q]}, {}, summary_quantities()[q].units);
    set_long_name(f, p, long_name(summary_quantities()[q].name));
  }
  if (m.top.type != CableEnd::Type::vehicle || m.top.vehicle.guidance.mode != Guidance::Mode::waypoints) return;
  const auto& w = m.top.vehicle.guidance.waypoints;
  std::vector<double> x, y;
  std::vector<long long> turn;
  for (const Waypoint& p : w) {
    x.push_back(p.x);
    y.push_back(p.y);
    turn.push_back(p.turn);
  }
  write_coordinate(f, "/waypoints", "waypoint", index_coordinate(w.size()), "1", "waypoint index");
  f.write("/waypoints/x", x, {w.size()}, "m");
  f.write("/waypoints/y", y, {w.size()}, "m");
  f.write("/waypoints/turn", turn, {w.size()}, "1");
  set_long_name(f, "/waypoints/x", "waypoint north (NED)");
  set_long_name(f, "/waypoints/y", "waypoint east (NED)");
  set_long_name(f, "/waypoints/turn", "turn the line ending here belongs to (0: straight leg)");
  for (const char* v : {"/waypoints/x", "/waypoints/y", "/waypoints/turn"}) attach_dims(f, v, "/waypoints", {"waypoint"});
  f.set_attr("/waypoints", "pattern", m.top.vehicle.guidance.pattern);
}

}  // namespace

void write_events(H5File& f, const std::string& group, const std::vector<Event>& events,
                  const std::vector<long long>* cases) {
  std::vector<double> t;
  std::vector<std::string> kind, detail;
  for (const Event& e : events) {
    t.push_back(e.time);
    kind.push_back(e.kind);
    detail.push_back(e.detail);
  }
  write_coordinate(f, group, "event", index_coordinate(events.size()), "1", "event index");
  f.write(group + "/time", t, {t.size()}, "s");
  set_long_name(f, group + "/time", "time of the event");
  f.write_strings(group + "/kind", kind);
  set_long_name(f, group + "/kind", "waypoint, turn_start, turn_end, power_limited, power_restored, lost_control, diverged");
  f.write_strings(group + "/detail", detail);
  set_long_name(f, group + "/detail", "which waypoint or turn, or the reason");
  std::vector<std::string> vars = {"/time", "/kind", "/detail"};
  if (cases) {
    f.write(group + "/case_row", *cases, {cases->size()}, "1");
    set_long_name(f, group + "/case_row", "row of the case in the study's case table");
    vars.push_back("/case_row");
  }
  for (const std::string& v : vars) attach_dims(f, group + v, group, {"event"});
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
  const StepStats& st = r.stats;
  f.set_attr("/", "steps_accepted", static_cast<long long>(st.accepted));
  f.set_attr("/", "steps_rejected", static_cast<long long>(st.rejected));
  f.set_attr("/", "newton_failures", static_cast<long long>(st.newton_failures));
  f.set_attr("/", "newton_iterations", static_cast<long long>(st.newton_iterations));
  f.set_attr("/", "jacobians", static_cast<long long>(st.jacobians));
  f.set_attr("/", "factorizations", static_cast<long long>(st.factorizations));
  f.set_attr("/", "step_min_s", st.min_step);
  f.set_attr("/", "step_max_s", st.max_step);
  f.set_attr("/", "initial_stability", r.stability.text());
  f.set_attr("/", "unstable_growth_rate_per_s", r.stability.growth_rate());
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

  if (!r.events.empty()) write_events(f, "/events", r.events);
  write_summary_and_waypoints(f, m, r);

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
