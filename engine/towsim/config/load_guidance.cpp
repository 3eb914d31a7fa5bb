#include "towsim/config/load_guidance.hpp"

#include <cmath>
#include <stdexcept>

#include "towsim/model/number_text.hpp"

namespace towsim::config {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kKnot = 1852.0 / 3600.0;

// The first pair of waypoints that coincide, or none.
struct Coincidence {
  std::size_t at = 0;  // the second of the pair; 0: none
  bool in_turn = false;  // on a turn (turn > 0), not on a straight line (a leg, a lane)
  std::string text() const { return "waypoints " + std::to_string(at - 1) + " and " + std::to_string(at) + " coincide"; }
};

Coincidence coincidence(const std::vector<Waypoint>& w) {
  for (std::size_t i = 1; i < w.size(); ++i)
    if (std::hypot(w[i].x - w[i - 1].x, w[i].y - w[i - 1].y) < 1e-6) return {i, w[i].turn > 0};
  return {};
}

// A generated pattern's waypoints coincide where a turn or a straight line is too small to draw: the
// problem is named at the key that sets it.
void pattern_coincidence(Section& s, const std::vector<Waypoint>& w, double spacing, const std::string& turn_key,
                         const std::string& line_key) {
  const Coincidence c = coincidence(w);
  if (c.at == 0) return;
  s.problem(c.in_turn ? turn_key : line_key, std::string(c.in_turn ? "the turns are" : "the straight lines are") +
                                                 " too small to draw with waypoints " + number_text(spacing) +
                                                 " m apart (" + c.text() + ")");
}

double side_sign(Section& s, const std::string& key) {
  return s.choice(key, {"starboard", "port"}, "starboard") == "starboard" ? 1.0 : -1.0;
}

void read_heading_mode(Section& g, Guidance& gd) {
  if (g.has("schedule"))
    for (Section e : g.list("schedule")) {
      const HeadingStep st{e.number("time_s", Limits::non_negative()), e.number("heading_deg", Limits::any()) * kDeg};
      if (!gd.schedule.empty() && st.time <= gd.schedule.back().time)
        e.problem("time_s", "must be later than the set point before it");
      gd.schedule.push_back(st);
      e.finish();
    }
  if (auto t = g.optional_sub("turn")) {
    if (!gd.schedule.empty()) g.problem("turn", "a heading schedule and a turn exclude each other");
    gd.turn = true;
    gd.turn_radius = 0.5 * t->number("diameter_m", Limits::positive());
    gd.turn_sign = side_sign(*t, "direction");
    gd.turn_start = t->number("start_s", Limits::non_negative());
    gd.turn_angle = t->number("angle_deg", 0.0, Limits::non_negative()) * kDeg;
    t->finish();
  }
}

void read_rudder_mode(Section& g, Vehicle& v) {
  Guidance& gd = v.guidance;
  for (Section e : g.list("rudder")) {
    const RudderCommand c{e.number("time_s", Limits::non_negative()), e.number("angle_deg", Limits::any()) * kDeg};
    if (!gd.rudder.empty() && c.time <= gd.rudder.back().time) e.problem("time_s", "must be later than the command before it");
    gd.rudder.push_back(c);
    e.finish();
  }
  gd.rudder_linear = g.choice("interpolation", {"hold", "linear"}, "hold") == "linear";
  for (int i = 0; i < v.surface_count(); ++i) {
    bool yaw_only = v.allocation(i, kChYaw) != 0.0;
    for (int k = 0; k < kChannels; ++k) yaw_only = yaw_only && (k == kChYaw || v.allocation(i, k) == 0.0);
    if (yaw_only) gd.rudder_surfaces.push_back(i);
  }
  if (gd.rudder_surfaces.empty()) g.problem("mode", "rudder mode needs a surface whose allocation is yaw alone (a rudder)");
}

void read_waypoint_list(Section& g, Guidance& gd) {
  if (g.has("waypoints") == g.has("waypoints_file")) {
    g.problem("waypoints", "waypoint mode needs exactly one of waypoints and waypoints_file");
    return;
  }
  if (g.has("waypoints")) {
    gd.pattern = "list";
    for (Section e : g.list("waypoints")) {
      gd.waypoints.push_back({e.number("x_m", Limits::any()), e.number("y_m", Limits::any()),
                              static_cast<int>(e.integer("turn", 0, 0, kMaxTurn))});
      e.finish();
    }
  } else {
    gd.pattern = "file";
    const std::string path = g.file_path("waypoints_file");
    try {
      if (!path.empty()) gd.waypoints = read_waypoints_csv(path);
    } catch (const std::runtime_error& e) {
      g.problem("waypoints_file", e.what());
    }
  }
}

}  // namespace

Survey read_survey(Section s) {
  Survey v;
  v.lane_spacing = s.number("lane_spacing_m", Limits::positive());
  v.min_turn_diameter = s.number("min_turn_diameter_m", Limits::positive());
  v.swath_length = s.number("swath_length_m", Limits::positive());
  v.speed = s.number("speed_kn", Limits::positive()) * kKnot;
  v.spacing = s.number("waypoint_spacing_m", Limits::positive());
  v.sweeps = static_cast<int>(s.integer("sweeps", 1, 10000));
  v.heading = s.number("heading_deg", 0.0, Limits::any()) * kDeg;
  v.side = side_sign(s, "side");
  s.finish();
  return v;
}

void read_guidance(Section g, Vehicle& v) {
  Guidance& gd = v.guidance;
  const std::string mode = g.choice("mode", {"heading", "rudder", "waypoints", "figure8", "preview"}, "heading");
  const bool has_heading = g.has("heading_deg");
  gd.heading = g.number("heading_deg", 0.0, Limits::any()) * kDeg;
  gd.heading_gain = g.number("heading_gain_per_s", 0.5, Limits::positive());
  if (g.has("max_turn_rate_deg_s") && g.has("min_turn_diameter_m"))
    g.problem("max_turn_rate_deg_s", "give at most one of max_turn_rate_deg_s and min_turn_diameter_m");
  gd.max_turn_rate = g.number("max_turn_rate_deg_s", 0.0, Limits::positive()) * kDeg;
  gd.min_turn_radius = 0.5 * g.number("min_turn_diameter_m", 0.0, Limits::positive());
  if (mode == "heading") {
    read_heading_mode(g, gd);
  } else if (mode == "rudder") {
    gd.mode = Guidance::Mode::rudder;
    read_rudder_mode(g, v);
  } else {
    gd.mode = Guidance::Mode::waypoints;
    gd.lookahead = g.number("lookahead_m", 50.0, Limits::positive());
    gd.acceptance_radius = g.number("acceptance_radius_m", 0.0, Limits::non_negative());
    bool pattern_failed = false;
    if (mode == "waypoints") {
      read_waypoint_list(g, gd);
    } else if (mode == "figure8") {
      Section f = g.sub("figure8");
      Figure8 f8;
      f8.turn_diameter = f.number("turn_diameter_m", Limits::positive());
      f8.leg_length = f.number("leg_length_m", Limits::positive());
      f8.first_turn_sign = side_sign(f, "direction");
      f8.spacing = f.number("waypoint_spacing_m", 10.0, Limits::positive());
      f8.loop_angle = f.number("loop_angle_deg", 360.0, Limits::closed(200.0, 360.0)) * kDeg;
      f8.heading = gd.heading;
      try {
        gd.waypoints = figure8_waypoints(f8);
        pattern_coincidence(f, gd.waypoints, f8.spacing, "turn_diameter_m", "leg_length_m");
      } catch (const std::length_error& e) {
        f.problem("waypoint_spacing_m", e.what());
        pattern_failed = true;
      }
      f.finish();
      gd.pattern = "figure8";
    } else {
      Section sr = g.sub("survey");
      Survey sv = read_survey(sr);
      sv.heading = has_heading ? gd.heading : sv.heading;
      try {
        SurveyPattern sp = survey_pattern(sv);
        gd.waypoints = std::move(sp.waypoints);
        gd.lane_order = std::move(sp.lane_order);
        gd.lane_turns = std::move(sp.turn_kind);
        pattern_coincidence(sr, gd.waypoints, sv.spacing, "min_turn_diameter_m", "swath_length_m");
      } catch (const std::length_error& e) {
        sr.problem("waypoint_spacing_m", e.what());
        pattern_failed = true;
      }
      gd.pattern_speed = sv.speed;
      gd.pattern = "survey";
    }
    // (a pattern that could not be generated has its problem already)
    if (gd.waypoints.size() < 2 && gd.pattern != "none" && !pattern_failed)
      g.problem("mode", "waypoint mode needs at least two waypoints");
    if (mode == "waypoints") {
      if (const Coincidence c = coincidence(gd.waypoints); c.at > 0)
        g.problem(g.has("waypoints") ? "waypoints" : "waypoints_file", c.text());
    }
    if (!has_heading && gd.waypoints.size() >= 2)  // start on the first line's heading
      gd.heading = std::atan2(gd.waypoints[1].y - gd.waypoints[0].y, gd.waypoints[1].x - gd.waypoints[0].x);
  }
  g.finish();
}

}  // namespace towsim::config
