#include "nav_commands.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "commands.hpp"
#include "common.hpp"
#include "towsim/config/load_model.hpp"
#include "towsim/io/h5_file.hpp"
#include "towsim/model/number_text.hpp"
#include "towsim/nav/patterns.hpp"
#include "towsim/run/summary.hpp"
#include "towsim/study/units.hpp"

namespace towsim::cli {

int preview_command(const std::string& config, const std::vector<std::string>& sets, const std::string& csv,
                    const std::string& png) {
  const Model m = load_configuration(config, configuration_source(config, sets));
  if (m.top.type != CableEnd::Type::vehicle || m.top.vehicle.guidance.mode != Guidance::Mode::waypoints)
    throw UsageError(config + ": no waypoints to preview (vehicle.guidance.mode is not waypoints, figure8 or preview)");
  const Guidance& g = m.top.vehicle.guidance;
  double length = 0.0;
  for (std::size_t i = 1; i < g.waypoints.size(); ++i)
    length += std::hypot(g.waypoints[i].x - g.waypoints[i - 1].x, g.waypoints[i].y - g.waypoints[i - 1].y);
  int turns = 0;
  for (const Waypoint& w : g.waypoints) turns = std::max(turns, w.turn);
  std::cout << config << ": " << g.pattern << " pattern, " << g.waypoints.size() << " waypoints, " << turns
            << " turns, " << length << " m";
  if (g.pattern_speed > 0) std::cout << ", " << length / g.pattern_speed << " s at " << g.pattern_speed << " m/s";
  std::cout << "\n";
  if (!g.lane_order.empty()) {
    std::cout << "lanes in the order flown:";
    for (int l : g.lane_order) std::cout << " " << l;
    std::cout << "\nlane changes:";
    for (const std::string& k : g.lane_turns) std::cout << " " << k;
    std::cout << "\n";
  }
  // Named for the configuration file, as towsim run's output: `name:` may hold anything, '/' and '..' too.
  const std::string out =
      csv.empty() ? "results/" + std::filesystem::path(config).stem().string() + "-waypoints.csv" : csv;
  try {
    write_waypoints_csv(out, g.waypoints, g.pattern_speed);
  } catch (const std::runtime_error& e) {  // (it throws only when the file cannot be written)
    throw io::WriteError(e.what());
  }
  std::cout << "wrote " << out << "\n";
  if (!png.empty()) {
    if (!run_python(postprocess_script("preview.py"), {out, png, m.name + " (" + g.pattern + ")"}))
      throw std::runtime_error("the pattern plot " + png + " could not be drawn (postprocess/preview.py failed)");
    std::cout << "wrote " << png << "\n";
  }
  return 0;
}

int summary_command(const std::string& run_h5, bool json) {
  const io::H5File f = io::H5File::open_read(run_h5);
  if (!f.exists("/summary"))
    throw std::runtime_error(run_h5 + ": not a run file with a summary (written by towsim run of this version)" +
                             (f.has_attr("/", "study") ? std::string("; it is a study file: 'towsim table ") + run_h5 +
                                                             "' prints its cases' values"
                                                       : std::string()));
  const std::string status = f.attr_string("/", "status");
  std::vector<std::pair<Quantity, double>> q;
  for (const Quantity& s : summary_quantities())
    if (f.exists("/summary/" + s.name)) q.push_back({s, f.read_doubles("/summary/" + s.name)[0]});
  std::vector<double> et;
  std::vector<std::string> ek, ed;
  if (f.exists("/events/time")) {
    et = f.read_doubles("/events/time");
    ek = f.read_strings("/events/kind");
    ed = f.read_strings("/events/detail");
  }
  auto json_str = [](const std::string& s) {
    std::string o = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') o += '\\';
      if (static_cast<unsigned char>(c) < 0x20) continue;
      o += c;
    }
    return o + "\"";
  };
  if (json) {
    std::cout << "{\"file\": " << json_str(run_h5) << ", \"status\": " << json_str(status) << ", \"summary\": {";
    for (std::size_t i = 0; i < q.size(); ++i) {
      std::cout << (i ? ", " : "") << json_str(q[i].first.name) << ": {\"value\": ";
      if (std::isfinite(q[i].second)) std::cout << exact_number_text(q[i].second);
      else std::cout << "null";
      std::cout << ", \"units\": " << json_str(q[i].first.units) << "}";
    }
    std::cout << "}, \"events\": [";
    for (std::size_t i = 0; i < et.size(); ++i) {
      std::cout << (i ? ", " : "") << "{\"time_s\": " << exact_number_text(et[i]) << ", ";
      std::cout << "\"kind\": " << json_str(ek[i]) << ", \"detail\": " << json_str(ed[i]) << "}";
    }
    std::cout << "]}\n";
    return 0;
  }
  std::cout << run_h5 << ": " << status << "\n";
  for (const auto& [s, v] : q) {
    const bool angle = s.units == "rad";
    const double shown = angle ? v * 180.0 / 3.14159265358979323846 : v;
    const std::string text = std::isfinite(shown) ? study::format_quantity(s.name, shown, 4) : "nan";
    std::printf("  %-26s %14s %s\n", s.name.c_str(), text.c_str(), angle ? "deg" : s.units.c_str());
  }
  std::size_t waypoints = 0;
  for (const std::string& k : ek) waypoints += k == "waypoint";
  std::cout << "events (" << et.size() << ", of which " << waypoints << " waypoints):\n";
  for (std::size_t i = 0; i < et.size(); ++i)
    if (ek[i] != "waypoint") std::printf("  %10.2f s  %-16s %s\n", et[i], ek[i].c_str(), ed[i].c_str());
  return 0;
}

}  // namespace towsim::cli
