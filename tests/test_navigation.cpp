// Navigation: waypoint following with the coupled tow, turn diameters in heading and waypoint modes, the
// generated figure-8 and survey patterns, rudder mode, phases and events, and the per-phase summary.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "support.hpp"
#include "towsim/nav/guidance_law.hpp"
#include "towsim/nav/patterns.hpp"
#include "towsim/run/summary.hpp"

using namespace towsim;
using towsim::test::channel;
using towsim::test::load;

namespace {

constexpr double kPi = 3.14159265358979323846;

RunResult fly(const Model& m) {
  const RunResult r = run_simulation(m, initial_state(m));
  INFO(r.status.str());
  REQUIRE(r.status.code == RunStatus::Code::ok);
  return r;
}

// A summary quantity by name (a test failure for a name the summary does not have).
double summary_value(const CaseSummary& s, const std::string& name) {
  for (std::size_t q = 0; q < summary_quantities().size(); ++q)
    if (summary_quantities()[q].name == name) return s.values[q];
  FAIL("no quantity " << name);
  return 0.0;
}

// Least-squares circle (Kasa) through the RMV's track over the samples where keep(i) holds: diameter [m].
template <class Keep>
double track_diameter(const RunResult& r, Keep keep) {
  const auto &x = channel(r, "rmv_x"), &y = channel(r, "rmv_y");
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < x.size(); ++i)
    if (keep(i)) {
      const Eigen::Vector3d row(2 * x[i], 2 * y[i], 1.0);
      A += row * row.transpose();
      b += row * (x[i] * x[i] + y[i] * y[i]);
    }
  const Eigen::Vector3d c = A.ldlt().solve(b);
  return 2.0 * std::sqrt(c[2] + c[0] * c[0] + c[1] * c[1]);
}

std::vector<std::string> alone() { return {"end_body=null", "cable=null", "towfish=null"}; }

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

TEST_CASE("waypoints: from an offset start the cross-track error decays, and every waypoint is passed in order",
          "[navigation][waypoints]") {
  // A line 40 m to starboard of the start, then a 90 deg turn to port onto a second line; the coupled tow.
  const Model m = load("default.yaml",
                       {"vehicle.guidance.turn=null", "vehicle.guidance.mode=waypoints", "vehicle.guidance.heading_deg=0",
                        "vehicle.guidance.waypoints=[{x_m: 0, y_m: 40}, {x_m: 600, y_m: 40}, {x_m: 1200, y_m: 40}, "
                        "{x_m: 1200, y_m: -560}]",
                        "simulation.duration_s=400"});
  const RunResult r = fly(m);
  const auto &t = channel(r, "time"), &e = channel(r, "rmv_cross_track"), &k = channel(r, "rmv_waypoint");
  REQUIRE(std::abs(e.front() + 40.0) < 1e-6);  // 40 m to port of the line
  // On the first line the error grows by no more than 0.1 % of its start (the rudder's side force first
  // pushes the vehicle the other way: 1.3 cm measured) and then decays; on the second it is below 2 m from 150 s
  // (about 750 m of track at 5.0 m/s, lookahead 50 m); on the third below 5 m a minute after the 90 deg
  // turn onto it.
  double first = 0.0, second = 0.0, third = 0.0, t3 = -1.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (k[i] == 1.0) first = std::max(first, std::abs(e[i]));
    if (k[i] == 2.0 && t[i] >= 150.0) second = std::max(second, std::abs(e[i]));
    if (k[i] == 3.0 && t3 < 0.0) t3 = t[i];
    if (k[i] == 3.0 && t[i] >= t3 + 60.0) third = std::max(third, std::abs(e[i]));
  }
  INFO("largest cross-track error on line 1 " << first << " m, on line 2 after 150 s " << second
                                              << " m, on line 3 after a minute " << third << " m");
  CHECK(first <= 40.04);
  CHECK(second < 2.0);
  CHECK(third < 5.0);
  // Each waypoint once, in order, at increasing times; the list is done at the end (k = count).
  std::vector<std::string> seen;
  double last = -1.0;
  for (const Event& ev : r.events)
    if (ev.kind == "waypoint") {
      seen.push_back(ev.detail);
      CHECK(ev.time > last);
      last = ev.time;
    }
  CHECK(seen == std::vector<std::string>{"waypoint 1", "waypoint 2", "waypoint 3"});
  CHECK(k.back() == 4.0);
}

TEST_CASE("turns: a steady turn's measured diameter is within 5 % of the commanded one", "[navigation][turn]") {
  auto settled_turn = [](const RunResult& r, double from) {
    const auto& t = channel(r, "time");
    const auto& ph = channel(r, "phase");
    return track_diameter(r, [&](std::size_t i) { return t[i] >= from && ph[i] == 1.0; });
  };
  SECTION("heading mode, the RMV alone") {
    const Model m = load("default.yaml", with(alone(), {"vehicle.guidance.turn.start_s=10", "vehicle.guidance.turn.angle_deg=0",
                                                        "simulation.duration_s=250"}));
    const double d = settled_turn(fly(m), 60.0);
    INFO("measured " << d << " m for 250 m");
    CHECK(d == Approx(250.0).epsilon(0.05));
  }
  SECTION("heading mode, with the default tow") {
    const Model m = load("default.yaml", {"vehicle.guidance.turn.start_s=10", "vehicle.guidance.turn.angle_deg=0",
                                          "simulation.duration_s=250"});
    const double d = settled_turn(fly(m), 60.0);
    INFO("measured " << d << " m for 250 m");
    CHECK(d == Approx(250.0).epsilon(0.05));
  }
  SECTION("waypoint mode (a figure 8's first circle), the RMV alone and with the default tow") {
    for (bool tow : {false, true}) {
      std::vector<std::string> s = {"vehicle.guidance.turn=null", "vehicle.guidance.mode=figure8",
                                    "vehicle.guidance.figure8={turn_diameter_m: 300, leg_length_m: 200}",
                                    "simulation.duration_s=230"};
      if (!tow) s = with(alone(), s);
      const RunResult r = fly(load("default.yaml", s));
      const auto& turn = channel(r, "turn");
      const auto& t = channel(r, "time");
      const double d = track_diameter(r, [&](std::size_t i) { return turn[i] == 1.0 && t[i] > 36.0 + 40.0; });
      INFO((tow ? "with the tow: " : "alone: ") << "measured " << d << " m for 300 m");
      CHECK(d == Approx(300.0).epsilon(0.05));
    }
  }
}

TEST_CASE("heading mode: a set-point table with a turn-rate limit turns steadily at the limit", "[navigation][heading]") {
  const Model m = load("default.yaml", with(alone(), {"vehicle.guidance.turn=null", "vehicle.guidance.max_turn_rate_deg_s=2",
                                                      "vehicle.guidance.schedule=[{time_s: 10, heading_deg: 90}, {time_s: 120, heading_deg: 30}]",
                                                      "simulation.duration_s=200"}));
  const RunResult r = fly(m);
  const auto &t = channel(r, "time"), &yaw = channel(r, "rmv_yaw"), &cmd = channel(r, "rmv_heading_command");
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] > 15.0 && t[i] < 50.0) {  // ramping 0 -> 90 deg at 2 deg/s from 10 s (the command is exact)
      const std::size_t j = i - 10;  // 1 s earlier at 10 Hz
      CHECK((cmd[i] - cmd[j]) / (t[i] - t[j]) == Approx(2.0 * kPi / 180.0).epsilon(1e-6));
    }
  }
  auto at = [&](double when) {
    std::size_t i = 0;
    while (t[i] < when) ++i;
    return i;
  };
  CHECK(yaw[at(110)] == Approx(0.5 * kPi).margin(0.5 * kPi / 180.0));  // settled at 90 deg within 0.5 deg
  CHECK(yaw[at(199)] == Approx(kPi / 6.0).margin(0.5 * kPi / 180.0));
  int starts = 0;
  for (const Event& e : r.events) starts += e.kind == "turn_start";
  CHECK(starts == 2);
}

TEST_CASE("rudder mode: the actuator command channel is the rudder table", "[navigation][rudder]") {
  const Model m = load("default.yaml", with(alone(), {"vehicle.guidance.turn=null", "vehicle.guidance.mode=rudder",
                                                      "vehicle.guidance.rudder=[{time_s: 0, angle_deg: 0}, {time_s: 20, angle_deg: -3}, "
                                                      "{time_s: 50, angle_deg: 2}, {time_s: 70, angle_deg: 0}]",
                                                      "simulation.duration_s=90"}));
  const RunResult r = fly(m);
  const auto &t = channel(r, "time"), &c = channel(r, "rmv_command_rudder"), &yaw = channel(r, "rmv_yaw");
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double expect = t[i] < 20 ? 0.0 : t[i] < 50 ? -3.0 : t[i] < 70 ? 2.0 : 0.0;
    CHECK(c[i] * 180.0 / kPi == Approx(expect).margin(1e-12));
  }
  // The vehicle answers (the heading changes), and the roll, pitch and depth loops stay on.
  CHECK(std::abs(yaw[t.size() - 1]) > 0.2);
  CHECK(std::abs(channel(r, "rmv_depth").back() - 3.0) < 0.3);
  SECTION("linear interpolation") {
    const Model ml = load("default.yaml", with(alone(), {"vehicle.guidance.turn=null", "vehicle.guidance.mode=rudder",
                                                         "vehicle.guidance.interpolation=linear",
                                                         "vehicle.guidance.rudder=[{time_s: 0, angle_deg: 0}, {time_s: 10, angle_deg: 3}]",
                                                         "simulation.duration_s=15"}));
    const RunResult rl = fly(ml);
    const auto &tl = channel(rl, "time"), &cl = channel(rl, "rmv_command_rudder");
    for (std::size_t i = 0; i < tl.size(); ++i)
      CHECK(cl[i] * 180.0 / kPi == Approx(0.3 * std::min(tl[i], 10.0)).margin(1e-9));
  }
}

TEST_CASE("figure 8: two turn phases of the expected durations, the level window before them", "[navigation][figure8]") {
  const Model m = load("figure8.yaml");
  const RunResult r = fly(m);
  const auto &t = channel(r, "time"), &ph = channel(r, "phase"), &turn = channel(r, "turn"), &u = channel(r, "rmv_speed");
  // Turn phases: contiguous runs of samples with phase turn, numbered by the turn channel.
  std::vector<std::pair<double, double>> turns;  // start, end
  std::vector<double> mean_speed;
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const bool in = ph[i] == 1.0;
    const bool starts = in && (i == 0 || ph[i - 1] != 1.0 || turn[i - 1] != turn[i]);
    if (starts) {
      if (!turns.empty()) mean_speed.push_back(sum / n);
      turns.push_back({t[i], t[i]});
      sum = 0;
      n = 0;
    }
    if (in) {
      turns.back().second = t[i];
      sum += u[i];
      ++n;
    }
  }
  mean_speed.push_back(sum / n);
  REQUIRE(turns.size() == 2);
  // Each a full circle of 250 m diameter: pi D / U at the turn's mean speed through the water, within 5 %
  // (the track's diameter is within a few percent; there is no current, so the speed over ground is U).
  for (int k = 0; k < 2; ++k) {
    INFO("turn " << k + 1 << ": " << turns[k].second - turns[k].first << " s at " << mean_speed[k] << " m/s");
    CHECK(turns[k].second - turns[k].first == Approx(kPi * 250.0 / mean_speed[k]).epsilon(0.05));
  }
  // The first turn starts at the end of the 400 m leg (400 m / 5.56 m/s = 72 s); the level window (10 s)
  // lies before it, all in level flight.
  CHECK(turns[0].first == Approx(400.0 / u.front()).epsilon(0.02));
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] < turns[0].first) CHECK(ph[i] == 0.0);
  CHECK(turns[1].first == Approx(turns[0].second).margin(0.11));  // turn 2 follows turn 1 at the crossing
  // The events say the same.
  std::vector<std::string> kinds;
  for (const Event& e : r.events)
    if (e.kind != "waypoint") kinds.push_back(e.kind + " " + e.detail);
  CHECK(kinds == std::vector<std::string>{"turn_start turn 1", "turn_end turn 1", "turn_start turn 2", "turn_end turn 2"});
}

TEST_CASE("per-phase summary equals a hand computation on a synthetic history", "[navigation][summary]") {
  const Model m = load("prescribed.yaml");
  RunResult r;
  TimeHistory& h = r.history;
  h.names = {"time", "phase", "tension_top", "depth", "roll"};
  h.units = {"s", "1", "N", "m", "rad"};
  h.columns.assign(5, {});
  // 0..29 s level (tension 1000 + t), 30..49 s turn, 50..59 s transition, 60..69 s level again.
  for (int i = 0; i < 70; ++i) {
    const double t = i;
    const double phase = i < 30 ? 0 : i < 50 ? 1 : i < 60 ? 2 : 0;
    h.columns[0].push_back(t);
    h.columns[1].push_back(phase);
    h.columns[2].push_back(1000.0 + t + (i == 55 ? -700.0 : 0.0));  // the turn's minimum in the transition
    h.columns[3].push_back(i == 65 ? 500.0 : 100.0 - 0.1 * t);       // a spike after it: not in the turn
    h.columns[4].push_back(i == 40 ? -0.3 : 0.01 * (i % 3));
  }
  const CaseSummary s = summarize(m, r);
  auto value = [&](const std::string& name) { return summary_value(s, name); };
  // Level: the mean over the 10 s window before the first turn sample (t = 30): samples 20..29.
  double level_tension = 0, level_depth = 0;
  for (int i = 20; i < 30; ++i) {
    level_tension += 1000.0 + i;
    level_depth += 100.0 - 0.1 * i;
  }
  CHECK(value("tension_top_level") == Approx(level_tension / 10.0).epsilon(1e-15));
  CHECK(value("depth_level") == Approx(level_depth / 10.0).epsilon(1e-15));
  // Turn: extremes over the turn and transition samples (30..59).
  CHECK(value("tension_top_turn_min") == Approx(1000.0 + 55.0 - 700.0));
  CHECK(value("tension_top_turn_max") == Approx(1000.0 + 59.0));
  CHECK(value("depth_turn_max") == Approx(100.0 - 3.0));  // the spike at 65 s is level flight again
  CHECK(value("depth_turn_min") == Approx(100.0 - 5.9));
  CHECK(value("roll_turn_max_abs") == Approx(0.3));
  CHECK(std::isnan(value("rpm_level")));  // no vehicle
  // A straight run has level values over its last 10 s (t >= 69 - 10) and no turn values: it never turned (the whole
  // run's extremes are the channels' extrema).
  for (auto& c : h.columns[1]) c = 0.0;
  const CaseSummary straight = summarize(m, r);
  const auto of = summary_value;
  CHECK(of(straight, "tension_top_level") == Approx(1000.0 + 64.0));  // samples 59..69 (t >= 69 - 10)
  for (const char* q : {"tension_top_turn_min", "tension_top_turn_max", "depth_turn_max", "roll_turn_max_abs"}) {
    INFO(q);
    CHECK(std::isnan(of(straight, q)));
  }
  // A straight run that failed has no level values either.
  r.status.code = RunStatus::Code::diverged;
  const CaseSummary failed = summarize(m, r);
  CHECK(std::isnan(failed.values[0]));
  CHECK(std::isnan(of(failed, "tension_top_turn_min")));
}

TEST_CASE("the turn values cover the tow's overshoot after the turn: the default run's peaks are its turn maxima",
          "[navigation][summary]") {
  // With 30 s of transition, the tension's overshoot 40 s after the turn's end (12 784 N) and the towfish's
  // depth overshoot 60 s after (101.25 m) were level flight again: tension_top_turn_max read the level
  // tension at the turn's start. From the turn's start on, the largest values are these overshoots.
  const Model m = load("default.yaml", {});
  const RunResult r = fly(m);  // (ok, or it fails here)
  const CaseSummary s = summarize(m, r);
  const auto &t = channel(r, "time"), &ph = channel(r, "phase");
  std::size_t first = 0;
  while (first < t.size() && ph[first] != 1.0) ++first;
  REQUIRE(first < t.size());
  for (const char* c : {"tension_top", "depth"}) {
    const auto& v = channel(r, c);
    const auto peak = std::max_element(v.begin() + static_cast<long>(first), v.end());
    INFO(c << " peaks at t = " << t[static_cast<std::size_t>(peak - v.begin())] << " s");
    CHECK(summary_value(s, std::string(c) + "_turn_max") == *peak);
    CHECK(*peak > v[first]);  // an overshoot beyond the value at the turn's start, not the level value
  }
}

TEST_CASE("figure 8: loops of less than a circle join on the crossing leg, which crosses the leg's line halfway",
          "[navigation][figure8]") {
  for (const double loop_deg : {360.0, 300.0, 270.0, 200.0})
    for (const double sign : {1.0, -1.0}) {
      INFO("loop " << loop_deg << " deg, first turn " << (sign > 0 ? "starboard" : "port"));
      Figure8 f;
      f.turn_diameter = 250.0;
      f.leg_length = 400.0;
      f.heading = 0.4;
      f.first_turn_sign = sign;
      f.spacing = 10.0;
      f.loop_angle = loop_deg * kPi / 180.0;
      f.start = Eigen::Vector2d(30.0, -20.0);
      const std::vector<Waypoint> w = figure8_waypoints(f);
      // In the leg's frame: along (x), to starboard (y); the first loop's centre at (400, sign R).
      const Eigen::Vector2d h(std::cos(f.heading), std::sin(f.heading)), n(-h.y(), h.x());
      const double R = 125.0, phi = f.loop_angle;
      std::vector<Eigen::Vector2d> q;
      for (const Waypoint& p : w) q.push_back({(Eigen::Vector2d(p.x, p.y) - f.start).dot(h), (Eigen::Vector2d(p.x, p.y) - f.start).dot(n)});
      // The crossing leg's half length, from the loop's end (1 - cos phi) R off the line at heading phi.
      const double half = loop_deg < 360.0 ? R * (1.0 - std::cos(phi)) / -std::sin(phi) : 0.0;
      const Eigen::Vector2d c1(400.0, sign * R), d(std::cos(sign * phi), std::sin(sign * phi));
      const Eigen::Vector2d b = c1 + sign * R * Eigen::Vector2d(std::sin(sign * phi), -std::cos(sign * phi));
      const Eigen::Vector2d m = b + half * d, c2 = 2.0 * m - c1;
      CHECK(m.y() == Approx(0.0).margin(1e-9));  // the crossing leg crosses the leg's line
      double gap = 0.0;
      int after = 0;
      for (std::size_t i = 0; i < w.size(); ++i) {
        if (i > 0) gap = std::max(gap, (q[i] - q[i - 1]).norm());
        const double on_c1 = std::abs((q[i] - c1).norm() - R), on_c2 = std::abs((q[i] - c2).norm() - R);
        const Eigen::Vector2d rel = q[i] - m;
        const double on_cross = std::abs(rel.x() * d.y() - rel.y() * d.x());
        if (w[i].turn == 1) CHECK(std::min(on_c1, on_cross) < 1e-6);
        if (w[i].turn == 2) CHECK(std::min(on_c2, on_cross) < 1e-6);
        if (w[i].turn == 0) CHECK(q[i].y() == Approx(0.0).margin(1e-6));  // both legs on the line
        if (w[i].turn == 0 && i > 0 && w[i - 1].turn == 2) ++after;
        if (w[i].turn != 0 && on_cross < 1e-6 && std::min(on_c1, on_c2) > 1e-6)
          CHECK(w[i].turn == (rel.dot(d) <= 1e-9 ? 1 : 2));  // half of the crossing leg to each turn
      }
      CHECK(gap <= f.spacing + 1e-9);
      CHECK(after == 1);  // one leg out, after turn 2
      // The exit leg leaves on the line, heading the leg's way, from the second loop's end 2 m - (400, 0).
      const Eigen::Vector2d exit_start = 2.0 * m - Eigen::Vector2d(400.0, 0.0);
      std::size_t k = 0;
      while (w[k].turn != 2) ++k;
      while (w[k].turn == 2) ++k;
      CHECK((q[k - 1] - exit_start).norm() < 1e-6);
      CHECK((q.back() - exit_start).x() == Approx(400.0).margin(1e-6));
      // Turn 1's loop ends at b, where the crossing leg (or, after a full circle, turn 2) begins: the heading
      // has turned by the loop angle there.
      std::size_t e = 0;
      while (w[e].turn != 1) ++e;
      while (w[e + 1].turn == 1 && std::abs((q[e + 1] - c1).norm() - R) < 1e-6) ++e;
      CHECK((q[e] - b).norm() < 1e-6);
    }
}

TEST_CASE("preview: a survey's geometry holds exactly, interleaved lanes keep the minimum turn diameter",
          "[navigation][preview]") {
  Survey s;
  s.lane_spacing = 100.0;
  s.min_turn_diameter = 250.0;
  s.swath_length = 1500.0;
  s.spacing = 50.0;
  s.sweeps = 7;
  s.heading = 0.3;
  s.start = Eigen::Vector2d(100.0, -50.0);
  const SurveyPattern p = survey_pattern(s);
  const Eigen::Vector2d u(std::cos(s.heading), std::sin(s.heading)), n(-u.y(), u.x());
  // Every lane flown once; consecutive lanes at least a turn diameter apart unless joined by a keyhole.
  std::vector<int> order = p.lane_order;
  REQUIRE(order.size() == 7);
  std::sort(order.begin(), order.end());
  for (int l = 0; l < 7; ++l) CHECK(order[l] == l);
  for (std::size_t i = 0; i + 1 < p.lane_order.size(); ++i)
    CHECK((p.turn_kind[i] == "keyhole" || std::abs(p.lane_order[i + 1] - p.lane_order[i]) * 100.0 >= 250.0));
  // Lanes: straight waypoints (turn 0) lie on lane lines (lateral offset k * spacing) at along-track
  // multiples of the spacing from 0 to the swath length: 31 on the first lane, 30 on the others (their
  // first is the last waypoint of the turn onto them).
  std::vector<int> per_lane(7, 0);
  for (const Waypoint& w : p.waypoints) {
    const Eigen::Vector2d r = Eigen::Vector2d(w.x, w.y) - s.start;
    if (w.turn != 0) continue;
    const double lateral = r.dot(n), along = r.dot(u);
    const double lane = std::round(lateral / 100.0);
    CHECK(lateral == Approx(lane * 100.0).margin(1e-9));
    CHECK(along == Approx(50.0 * std::round(along / 50.0)).margin(1e-9));
    CHECK(along >= -1e-9);
    CHECK(along <= 1500.0 + 1e-9);
    ++per_lane[static_cast<int>(lane)];
  }
  for (int l = 0; l < 7; ++l) CHECK(per_lane[l] == (l == p.lane_order[0] ? 31 : 30));
  // Turns: consecutive turn waypoints are never more than the spacing apart, and every three consecutive
  // waypoints of one arc lie on a circle of the minimum turn diameter (or on the straight between two
  // quarter circles).
  int arcs = 0;
  for (std::size_t i = 1; i + 1 < p.waypoints.size(); ++i) {
    const Waypoint &a = p.waypoints[i - 1], &b = p.waypoints[i], &c = p.waypoints[i + 1];
    if (b.turn == 0) continue;
    CHECK(std::hypot(b.x - a.x, b.y - a.y) <= 50.0 + 1e-9);
    if (a.turn != b.turn || c.turn != b.turn) continue;
    // Circumradius of a, b, c.
    const double ab = std::hypot(b.x - a.x, b.y - a.y), bc = std::hypot(c.x - b.x, c.y - b.y), ca = std::hypot(a.x - c.x, a.y - c.y);
    const double area2 = std::abs((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
    if (area2 < 1e-6 * ab * bc) continue;  // collinear: the straight of a wide lane change
    const double R = ab * bc * ca / (2.0 * area2);
    if (std::abs(R - 125.0) > 1e-6) {
      // Three points across the junction of two arcs: allowed, but no tighter than the minimum.
      CHECK(R >= 125.0 - 1e-6);
    } else {
      ++arcs;
    }
  }
  CHECK(arcs > 20);
  // 7 lanes 100 m apart with 250 m turns: interleaved, every change at least 3 lanes wide, no keyhole.
  for (std::size_t i = 0; i + 1 < p.lane_order.size(); ++i)
    CHECK(std::abs(p.lane_order[i + 1] - p.lane_order[i]) >= 3);
  CHECK(std::count(p.turn_kind.begin(), p.turn_kind.end(), "keyhole") == 0);
  // 6 lanes cannot all be joined by changes of 3 or more starting from lane 0 (0-3 and 0-4-1-5-2 dead-end):
  // exactly one keyhole.
  s.sweeps = 6;
  const SurveyPattern six = survey_pattern(s);
  CHECK(std::count(six.turn_kind.begin(), six.turn_kind.end(), "keyhole") == 1);
}

TEST_CASE("towsim preview and towsim summary", "[navigation][cli]") {
  const towsim::test::TempDir tmp("nav");
  const std::filesystem::path d = tmp.path;
  const std::string cfg = std::string(TOWSIM_CONFIG_DIR) + "/survey.yaml";
  const auto p = towsim::test::towsim_cli("preview " + cfg + " -o " + (d / "w.csv").string());
  INFO(p.out);
  REQUIRE(p.code == 0);
  CHECK_THAT(p.out, Catch::Contains("lanes in the order flown"));
  // What preview writes (x_m,y_m,turn,t_s) reads back as the pattern's waypoints, the times read past.
  const std::vector<Waypoint> w = read_waypoints_csv((d / "w.csv").string());
  const std::vector<Waypoint> pattern = load("survey.yaml").top.vehicle.guidance.waypoints;
  REQUIRE(w.size() == pattern.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    CHECK(std::abs(w[i].x - pattern[i].x) <= 1e-9 * std::max(1.0, std::abs(pattern[i].x)));
    CHECK(std::abs(w[i].y - pattern[i].y) <= 1e-9 * std::max(1.0, std::abs(pattern[i].y)));
    CHECK(w[i].turn == pattern[i].turn);
  }
  // Columns named by the header may come in any order.
  {
    std::ofstream os(d / "swapped.csv");
    os << "turn,y_m,x_m\n0,0,0\n2,5,100\n";
  }
  const std::vector<Waypoint> swapped = read_waypoints_csv((d / "swapped.csv").string());
  REQUIRE(swapped.size() == 2);
  CHECK(swapped[1].x == 100.0);
  CHECK(swapped[1].y == 5.0);
  CHECK(swapped[1].turn == 2);
  const auto run = towsim::test::towsim_cli("run " + std::string(TOWSIM_CONFIG_DIR) + "/figure8.yaml -o " + (d / "f8.h5").string());
  REQUIRE(run.code == 0);
  const auto s = towsim::test::towsim_cli("summary " + (d / "f8.h5").string());
  INFO(s.out);
  CHECK(s.code == 0);
  CHECK_THAT(s.out, Catch::Contains("tension_top_level"));
  CHECK_THAT(s.out, Catch::Contains("turn_start       turn 2"));
  // Step counts print as integers, and no value prints as -0.0000.
  CHECK_THAT(s.out, Catch::Matches("[\\s\\S]*steps_accepted +[0-9]+ 1\n[\\s\\S]*"));
  CHECK_THAT(s.out, !Catch::Contains("-0.0000") && !Catch::Contains(".0000 1\n  steps_rejected"));
  const auto j = towsim::test::towsim_cli("summary --json " + (d / "f8.h5").string());
  CHECK_THAT(j.out, Catch::Contains("\"kind\": \"turn_end\""));
  CHECK(towsim::test::towsim_cli("preview " + std::string(TOWSIM_CONFIG_DIR) + "/prescribed.yaml -o " + (d / "x.csv").string()).code == 2);
}

TEST_CASE("the prescribed tow point's turn has phases and events too", "[navigation][phases]") {
  // prescribed.yaml: 10 kn, a 360 deg turn of 250 m diameter from 60 s: pi 250 / 5.144 = 152.7 s of turn,
  // then 90 s of transition (phases.settle_s) and level flight again.
  const Model m = load("prescribed.yaml", {"simulation.duration_s=320"});
  REQUIRE(m.phases.settle == 90.0);
  const RunResult r = fly(m);
  const double end = 60.0 + kPi * 250.0 / m.tow.speed;
  const auto &t = channel(r, "time"), &ph = channel(r, "phase");
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double expect = t[i] < 60.0 ? 0 : t[i] < end ? 1 : t[i] < end + 90.0 ? 2 : 0;
    if (std::abs(t[i] - 60.0) > 0.06 && std::abs(t[i] - end) > 0.06 && std::abs(t[i] - end - 90.0) > 0.06)
      CHECK(ph[i] == expect);
  }
  REQUIRE(r.events.size() == 2);
  CHECK(r.events[0].kind == "turn_start");
  CHECK(r.events[0].time == Approx(60.0).margin(0.05));  // found after the step that enters the turn
  CHECK(r.events[1].kind == "turn_end");
  CHECK(r.events[1].time == Approx(end).margin(0.05));
}

TEST_CASE("heading mode: the one turn ends between steps, where esdirk3 and RK4 both put it", "[navigation][implicit]") {
  // default.yaml: a 360 deg turn of 250 m diameter from 60 s, ending near t = 184 s. The end is a jump of
  // dpsi_c/dt (and of the turned angle's own rate, U / R to 0): no implicit stage can straddle it. The turn
  // ends between steps (the guidance state's flag), and error-controlled steps end on it (guidance_step_bound).
  // Before, esdirk3 crossed it inside steps: 15 Newton failures with a fresh Jacobian there, steps down to
  // 45 us. The bound's floor is 1 ms, so no step may be shorter.
  const RunResult rk = fly(load("default.yaml", {"simulation.duration_s=200"}));
  const RunResult ed = fly(load("default.yaml", {"simulation.duration_s=200", "simulation.integrator=esdirk3"}));
  auto turn_end = [](const RunResult& r) {
    for (const Event& e : r.events)
      if (e.kind == "turn_end") return e.time;
    return -1.0;
  };
  INFO("turn end: rk4 " << turn_end(rk) << " s, esdirk3 " << turn_end(ed) << " s; esdirk3 steps " << ed.stats.min_step
                        << " .. " << ed.stats.max_step << " s, " << ed.stats.newton_failures << " Newton failures");
  REQUIRE(turn_end(rk) > 150.0);
  // RK4 ends it after the step (0.05 s) in which the turned angle passes 2 pi; esdirk3 within 1 ms of it.
  CHECK(turn_end(ed) == Approx(turn_end(rk)).margin(0.051));
  CHECK(ed.stats.min_step >= 0.999e-3);
  // The heading turned: 2 pi, overshot by at most 2 ms (or RK4's 0.05 s) of turning at U / R. The bound
  // ends the step on the turn's end at the speed of the step's start (or 1 ms, its floor, when less is
  // left), so a last step of seconds overshoots by what the speed changes within it: measured 4.98e-5 rad
  // (1.2 ms at U / R) since the step after the turn's start begins from the first-step estimate (run.cpp),
  // below 4.8e-5 rad before.
  const Model m = load("default.yaml", {});
  const double rate = 6.0 / 125.0;  // above U / R (U about 5.1 m/s)
  for (const RunResult* r : {&ed, &rk}) {
    const double turned = r->final_state[m.layout.top.guidance + 1];
    CHECK(turned >= 2.0 * kPi);
    CHECK(turned - 2.0 * kPi <= rate * (r == &ed ? 2e-3 : 0.05));
    CHECK(r->final_state[m.layout.top.guidance + 3] == 1.0);
  }
}
