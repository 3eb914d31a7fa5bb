// Prescribed tow point: a time table reproduces the analytic motion it samples, and towing through still
// water equals holding station in the opposite current (Galilean invariance of the fluid loads).
#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>

#include "support.hpp"
#include "towsim/physics/tow_point.hpp"

using namespace towsim;
using towsim::test::channel;
using towsim::test::load;

TEST_CASE("a tow-point table through a turn reproduces the analytic turn", "[towpoint]") {
  const Model turn = load("prescribed.yaml", {"simulation.duration_s=120", "tow_point.turn.start_s=10"});
  // Sample the analytic path at 0.5 s (positions only): the natural spline must follow it closely.
  std::ostringstream t, p;
  for (int i = 0; i <= 260; ++i) {
    const double ti = 0.5 * i;
    const auto s = tow_point(turn.tow, ti);
    t << (i ? ", " : "") << ti;
    p << (i ? ", " : "") << s.p.x() << ", " << s.p.y() << ", " << s.p.z();
  }
  const Model table = load("prescribed.yaml", {"simulation.duration_s=120", "tow_point.motion=table", "tow_point.speed_kn=null", "tow_point.heading_deg=null", "tow_point.depth_m=null", "tow_point.turn=null", 
                                            "tow_point.table.time_s=[" + t.str() + "]",
                                            "tow_point.table.position_m=[" + p.str() + "]", "initial.shape=straight",
                                            "initial.angle_deg=20"});
  for (double ti : {5.0, 10.25, 33.3, 77.7}) {
    const auto a = tow_point(turn.tow, ti), b = tow_point(table.tow, ti);
    // The spline cannot follow the jump of U^2/R = 0.21 m/s^2 in acceleration at the turn entry (t = 10 s):
    // its error there is of order jump * h^2 / 50 ~ 1e-3 m for h = 0.5 s; elsewhere it is far smaller.
    CHECK((a.p - b.p).norm() < 5e-3);
    CHECK((a.v - b.v).norm() < 5e-3);
  }
  // Dynamic runs from the same straight start: the cable and towfish follow the same path.
  const Model turn_s = load("prescribed.yaml", {"simulation.duration_s=120", "tow_point.turn.start_s=10",
                                             "initial.shape=straight", "initial.angle_deg=20"});
  const RunResult ra = run_simulation(turn_s, initial_state(turn_s));
  const RunResult rb = run_simulation(table, initial_state(table));
  REQUIRE(ra.status.code == RunStatus::Code::ok);
  REQUIRE(rb.status.code == RunStatus::Code::ok);
  const auto &za = channel(ra, "depth"), &zb = channel(rb, "depth");
  const auto &xa = channel(ra, "end_x"), &xb = channel(rb, "end_x");
  double dz = 0, dx = 0;
  for (std::size_t i = 0; i < za.size(); ++i) {
    dz = std::max(dz, std::abs(za[i] - zb[i]));
    dx = std::max(dx, std::abs(xa[i] - xb[i]));
  }
  // The spline's acceleration differs near the kink where the turn starts: allow 0.1 m.
  CHECK(dz < 0.1);
  CHECK(dx < 0.1);
}

TEST_CASE("towing through still water equals holding station in a current", "[towpoint][oracle]") {
  const Model towed = load("oracles/steady_tow_1000m.yaml");
  const Model held = load("oracles/steady_tow_1000m.yaml",
                          {"tow_point.speed_m_s=0", "environment.current_m_s=[-3.084, 0, 0]"});
  const SteadyState a = trim(towed), b = trim(held);
  CHECK(b.tension_top == Approx(a.tension_top).epsilon(1e-12));
  CHECK(b.depth == Approx(a.depth).epsilon(1e-12));
  CHECK(b.layback == Approx(a.layback).epsilon(1e-12));
  // And a cross current turns the whole steady shape into the relative flow, unchanged.
  const Model cross = load("oracles/steady_tow_1000m.yaml",
                           {"tow_point.speed_m_s=0", "environment.current_m_s=[0, 3.084, 0]", "simulation.duration_s=60"});
  const SteadyState c = trim(cross);
  CHECK(c.tension_top == Approx(a.tension_top).epsilon(1e-9));
  const RunResult r = run_simulation(cross, initial_state(cross));
  REQUIRE(r.status.code == RunStatus::Code::ok);
  CHECK(channel(r, "tension_top").back() == Approx(a.tension_top).epsilon(1e-6));
  CHECK(channel(r, "end_y").back() == Approx(a.layback).epsilon(1e-3));
}
