#include "towsim/io/cf.hpp"

#include <map>
#include <utility>

#include "towsim/git_commit.hpp"
#include "towsim/io/run_output.hpp"

namespace towsim::io {

namespace {

// Descriptions of the recorded channels (run/run.cpp) whose names are fixed.
const std::map<std::string, std::string>& channel_names() {
  static const std::map<std::string, std::string> m = {
      {"time", "time since the start of the run"},
      {"tension_top", "cable tension at the tow point"},
      {"tension_bottom", "cable tension at the towfish (lower end)"},
      {"tension_link_min", "smallest cable link tension (signed: below 0 a link is in compression)"},
      {"steps_accepted", "integration steps accepted"},
      {"steps_rejected", "integration steps rejected by the error control"},
      {"newton_failures", "implicit steps whose Newton iteration failed to converge"},
      {"step_min", "smallest integration step taken"},
      {"step_max", "largest integration step taken"},
      {"unstable_growth_rate", "growth rate of the fastest unstable mode of the initial (trimmed) state (0: stable)"},
      {"tow_x", "tow point north position (NED)"},
      {"tow_y", "tow point east position (NED)"},
      {"tow_z", "tow point down position (NED)"},
      {"end_x", "towfish (cable lower end) north position (NED)"},
      {"end_y", "towfish (cable lower end) east position (NED)"},
      {"end_z", "towfish (cable lower end) down position (NED)"},
      {"depth", "towfish depth"},
      {"layback", "towfish layback (horizontal distance behind the tow point)"},
      {"roll", "towfish roll angle"},
      {"pitch", "towfish pitch angle"},
      {"yaw", "towfish yaw angle"},
      {"speed_through_water", "towfish speed through the water"},
      {"link_drift", "largest relative cable link length drift"},
      {"rmv_x", "tow vehicle north position (NED)"},
      {"rmv_y", "tow vehicle east position (NED)"},
      {"rmv_depth", "tow vehicle depth"},
      {"rmv_roll", "tow vehicle roll angle"},
      {"rmv_pitch", "tow vehicle pitch angle"},
      {"rmv_yaw", "tow vehicle yaw angle"},
      {"rmv_speed", "tow vehicle speed through the water"},
      {"rmv_engine_rpm", "tow vehicle engine speed"},
      {"rmv_rack", "tow vehicle engine fuel rack (0 idle to 1 full)"},
      {"rmv_power", "tow vehicle engine power"},
      {"rmv_power_limited", "tow vehicle engine at its power limit (1) or not (0)"},
      {"rmv_thrust", "tow vehicle propeller thrust"},
      {"rmv_mast_immersion", "tow vehicle mast immersion"},
      {"rmv_heading_command", "tow vehicle commanded heading"},
      {"phase", "phase of the run: 0 level flight, 1 turn, 2 transition after a turn"},
      {"turn", "the turn a turn or transition sample belongs to (0 in level flight)"},
      {"rmv_waypoint", "tow vehicle active waypoint (the line from waypoint k - 1 to k)"},
      {"rmv_cross_track", "tow vehicle distance to starboard of the active waypoint line"},
      {"rmv_mass", "tow vehicle mass"},
      {"rmv_bg", "tow vehicle centre of gravity below the body origin, the hull's centre of buoyancy (the mast's buoyancy apart)"},
      {"rmv_fuel_fill", "tow vehicle fuel bag fill fraction"},
  };
  return m;
}

// Channels named after a part: {prefix, description in front of the part's name}.
const std::vector<std::pair<std::string, std::string>>& part_prefixes() {
  static const std::vector<std::pair<std::string, std::string>> p = {
      {"rmv_deflection_", "tow vehicle deflection of "}, {"rmv_command_", "tow vehicle commanded deflection of "},
      {"rmv_tank_", "tow vehicle water volume in ballast tank "}, {"deflection_", "towfish deflection of "},
      {"command_", "towfish commanded deflection of "}};
  return p;
}

// Summary quantities are `<channel>_<reduction>`; a few use a short channel name.
const std::vector<std::pair<std::string, std::string>>& reductions() {
  static const std::vector<std::pair<std::string, std::string>> r = {
      {"_turn_max_abs", "largest magnitude in the turn of "}, {"_turn_extreme", "signed extreme in the turn of "},
      {"_turn_min", "minimum in the turn of "},           {"_turn_max", "maximum in the turn of "},
      {"_level", "level flight (mean over the level window before the first turn) value of "}};
  return r;
}

std::string channel_long_name(const std::string& ch) {
  static const std::map<std::string, std::string> alias = {{"speed", "speed_through_water"}, {"rpm", "rmv_engine_rpm"}};
  const auto a = alias.find(ch);
  const std::string& name = a == alias.end() ? ch : a->second;
  if (const auto it = channel_names().find(name); it != channel_names().end()) return it->second;
  for (const auto& [prefix, text] : part_prefixes())
    if (name.rfind(prefix, 0) == 0 && name.size() > prefix.size()) return text + name.substr(prefix.size());
  std::string spelled = name;
  for (char& c : spelled)
    if (c == '_') c = ' ';
  return spelled;
}

}  // namespace

std::string program_version() { return std::string("towsim ") + TOWSIM_VERSION + " (git " + TOWSIM_GIT_COMMIT + ")"; }

void write_provenance(H5File& f, const std::string& title, const std::string& command) {
  const std::string now = utc_now();
  f.set_attr("/", "Conventions", std::string("CF-1.8"));
  f.set_attr("/", "title", title);
  f.set_attr("/", "source", program_version());
  f.set_attr("/", "history", now + " " + command + " (" + program_version() + ")");
  f.set_attr("/", "program", std::string("towsim"));
  f.set_attr("/", "version", std::string(TOWSIM_VERSION));
  f.set_attr("/", "git_commit", std::string(TOWSIM_GIT_COMMIT));
  f.set_attr("/", "created_utc", now);
}

std::string long_name(const std::string& name) {
  if (name == "power_limited_fraction") return "fraction of the run with the tow vehicle engine at its power limit";
  if (channel_names().count(name) != 0) return channel_names().at(name);
  for (const auto& [suffix, text] : reductions())
    if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      return text + channel_long_name(name.substr(0, name.size() - suffix.size()));
  return channel_long_name(name);
}

void set_long_name(H5File& f, const std::string& path, const std::string& text) { f.set_attr(path, "long_name", text); }

void write_coordinate(H5File& f, const std::string& group, const std::string& name, const std::vector<double>& values,
                      const std::string& units, const std::string& text) {
  const std::string p = group + "/" + name;
  f.write(p, values, {values.size()}, units);
  f.make_scale(p, name);
  set_long_name(f, p, text);
}

void write_coordinate(H5File& f, const std::string& group, const std::string& name,
                      const std::vector<long long>& values, const std::string& units, const std::string& text) {
  const std::string p = group + "/" + name;
  f.write(p, values, {values.size()}, units);
  f.make_scale(p, name);
  set_long_name(f, p, text);
}

void write_time_coordinate(H5File& f, const std::string& group, const std::vector<double>& values,
                           const std::string& text) {
  write_coordinate(f, group, "time", values, "s", text);
  f.set_attr(group + "/time", "standard_name", std::string("time"));
  f.set_attr(group + "/time", "axis", std::string("T"));
}

void attach_dims(H5File& f, const std::string& path, const std::string& group, const std::vector<std::string>& dims) {
  for (std::size_t k = 0; k < dims.size(); ++k) f.attach_scale(path, static_cast<unsigned>(k), group + "/" + dims[k], dims[k]);
}

void set_coordinates(H5File& f, const std::string& path, const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : " ") + n;
  if (!list.empty()) f.set_attr(path, "coordinates", list);
}

}  // namespace towsim::io
