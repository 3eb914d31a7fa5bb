// The tow vehicle at rest (trim/at_rest.hpp): the mast immersion it reports is where the dynamics let the
// released vehicle settle, its "sinks" is what the dynamics do, the heaviest state follows the tanks'
// schedules as the run does, the hanging tow weighs what its config says, and `towsim check` tells it.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "support.hpp"
#include "towsim/trim/at_rest.hpp"

using namespace towsim;
using towsim::test::channel;
using towsim::test::load;
using towsim::test::towsim_cli;

namespace {

// The vehicle alone, engine stopped and autopilot off, with its mast, CG, tanks and fuel on the vertical
// through the centre of buoyancy, so that it settles without trim and the report's l is exact.
Model level_at_rest(const std::vector<std::string>& extra) {
  std::vector<std::string> s = {"end_body=null", "cable=null", "towfish=null", "vehicle.mast.x_m=0",
                                "vehicle.mass.fixed_cg_m=[0, 0, 0.257]", "vehicle.tanks.0.position_m=[0, 0, 0.1]",
                                "vehicle.tanks.1.position_m=[0, 0, 0.1]", "vehicle.fuel.position_m=[0, 0, 0.25]",
                                "vehicle.control.enabled=false", "vehicle.guidance.turn=null",
                                "vehicle.propulsion.governor.kp_per_rpm=0", "vehicle.propulsion.governor.ki_per_rpm_s=0",
                                "simulation.integrator=rk4", "simulation.step_s=0.1"};
  s.insert(s.end(), extra.begin(), extra.end());
  return load("default.yaml", s);
}

RunResult release(const Model& m, double depth) {
  const Vehicle& v = m.top.vehicle;
  const BodySlots& B = m.layout.top;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(m.layout.size);
  x[B.pose + 2] = depth;
  x[B.pose + 3] = 1.0;
  for (int i = 0; i < B.tank_count; ++i) x[B.tanks + i] = v.tanks[i].initial;
  x[B.fuel] = v.fuel.initial_fill;
  return run_simulation(m, x);
}

}  // namespace

TEST_CASE("at rest: a released vehicle settles at the reported mast immersion, or sinks where the report says so",
          "[vehicle][hydrostatics]") {
  // The fixed mass that leaves `reserve` kg with the mast just under, from the report itself at 4493 kg.
  const double base = 4493.0;
  const AtRest ref = at_rest_report(level_at_rest({"vehicle.mass.fixed_mass_kg=4493"})).start;
  const auto with_reserve = [&](double reserve) {
    return level_at_rest({"vehicle.mass.fixed_mass_kg=" + std::to_string(base + ref.reserve() - reserve),
                          "simulation.duration_s=1500"});
  };
  SECTION("floats: 40 kg of reserve") {
    const Model m = with_reserve(40.0);
    const AtRestReport rep = at_rest_report(m);
    REQUIRE_FALSE(rep.start.sinks());
    CHECK(rep.tow == 0.0);
    // Burning the half-full fuel adds 84 kg: the heaviest state sinks, and the warning says when.
    CHECK(rep.heaviest.sinks());
    CHECK(rep.warning().find("once its fuel is burnt") != std::string::npos);
    // Released 0.5 m above where the report puts it (its mast's top stays above water as it overshoots).
    const double reported = rep.start.mast_immersion - m.top.vehicle.mast.foot_z;
    const RunResult r = release(m, reported - 0.5);
    INFO(r.status.str());
    REQUIRE(r.status.code == RunStatus::Code::ok);
    // After 1500 s it still heaves by millimetres (the cross-flow drag is quadratic, so the amplitude decays
    // like 1/t, not exponentially): the centre of the last 300 s of the oscillation (about 12 periods of
    // 25 s) is the equilibrium, within the 1 mm its decay shifts it.
    const auto centre = [&](const std::string& name) {
      const std::vector<double>& c = channel(r, name);
      const auto [lo, hi] = std::minmax_element(c.end() - 3000, c.end());
      return 0.5 * (*lo + *hi);
    };
    const double settled = centre("rmv_depth");
    INFO("reported " << reported << " m, settled about " << settled << " m");
    CHECK(std::abs(settled - reported) < 0.002);
    CHECK(std::abs(centre("rmv_mast_immersion") - rep.start.mast_immersion) < 0.002);
  }
  SECTION("sinks: 40 kg short") {
    const Model m = with_reserve(-40.0);
    const AtRestReport rep = at_rest_report(m);
    REQUIRE(rep.start.sinks());
    CHECK(rep.warning().find("would sink even with its tow recovered: 40 kg short of") != std::string::npos);
    // The run ends when the mast's top goes under (vehicle.limits.mast_top_depth_m, default 0), with the
    // hull axis 5.0 m deep.
    const RunResult r = release(m, 3.0);
    INFO(r.status.str());
    CHECK(r.status.code == RunStatus::Code::lost_control);
    CHECK(r.status.reason.find("submerged: the mast's top") != std::string::npos);
    CHECK(channel(r, "rmv_depth").back() == Approx(m.top.vehicle.mast.height - m.top.vehicle.mast.foot_z).margin(0.05));
    // Without that limit it sinks on, 392 N of weight against the hull's cross-flow drag, and does not come
    // back: 1500 s take it far below.
    Model deep = m;
    deep.top.vehicle.mast_top_limit = 1e6;
    const RunResult rd = release(deep, 3.0);
    const std::vector<double>& d = channel(rd, "rmv_depth");
    INFO(rd.status.str() << "; last depth " << d.back());
    CHECK(rd.status.code == RunStatus::Code::ok);
    CHECK(d.back() > 50.0);
    CHECK(d.back() > d[d.size() - 100]);
  }
}

TEST_CASE("at rest: the heaviest state has the fuel burnt and each tank at the fullest its schedule takes it to",
          "[vehicle][hydrostatics]") {
  // Bow tank (0.2 m^3, half full): vents 0.004 m^3/s for 40 s, empty (clamped) at 25 s; from 50 s floods
  // 0.004 m^3/s for 30 s, and from 60 s 0.002 m^3/s more for 20 s (overlapping): 0.12 + 0.04 = 0.16 m^3 at
  // 80 s, its fullest; then vents 0.004 m^3/s for 10 s. Stern tank: floods past its capacity (clamped at 0.2).
  const Model m = level_at_rest({"vehicle.tanks.0.schedule=[{start_s: 0, duration_s: 40, rate_m3_s: -0.004}, "
                                 "{start_s: 50, duration_s: 30, rate_m3_s: 0.004}, {start_s: 60, duration_s: 20, rate_m3_s: 0.002}, "
                                 "{start_s: 85, duration_s: 10, rate_m3_s: -0.004}]",
                                 "vehicle.tanks.1.schedule=[{start_s: 10, duration_s: 50, rate_m3_s: 0.004}]",
                                 "simulation.duration_s=100", "simulation.integrator=esdirk3", "vehicle.limits.mast_top_depth_m=1000",
                                 "simulation.step_s=null"});
  const std::vector<double> full = fullest_tanks(m.top.vehicle);
  REQUIRE(full.size() == 2);
  CHECK(full[0] == Approx(0.16).epsilon(1e-12));
  CHECK(full[1] == Approx(0.2).epsilon(1e-12));
  // The run's tanks follow the same flow (model/tank_flow.hpp), and esdirk3 ends its steps where each tank
  // empties or fills, so they reach their fullest and empty exactly, without passing them (both to 1e-12
  // m^3, rounding); the run's largest mass, both tanks at their fullest at t = 80 s, checks the pair.
  const RunResult r = release(m, 3.0);
  INFO(r.status.str());
  const std::vector<double>& bow = channel(r, "rmv_tank_bow");
  const std::vector<double>& stern = channel(r, "rmv_tank_stern");
  const std::vector<double>& mass = channel(r, "rmv_mass");
  CHECK(*std::max_element(bow.begin(), bow.end()) == Approx(full[0]).margin(1e-12));
  CHECK(*std::min_element(bow.begin(), bow.end()) == Approx(0.0).margin(1e-12));
  CHECK(*std::max_element(stern.begin(), stern.end()) == Approx(full[1]).margin(1e-12));
  const AtRest fullest = at_rest(m.top.vehicle, m.env.rho, full, m.top.vehicle.fuel.initial_fill);
  CHECK(*std::max_element(mass.begin(), mass.end()) == Approx(fullest.mass).margin(1e-3));
  // Heaviest: the tanks' extra water plus the burnt fuel replaced by sea water, 0.75 m^3 x 0.5 x (1025 - 800).
  const AtRestReport rep = at_rest_report(m);
  const double extra = 1025.0 * (0.16 - 0.1 + 0.2 - 0.1) + 0.75 * 0.5 * (1025.0 - 800.0);
  CHECK(rep.heaviest.mass - rep.start.mass == Approx(extra).epsilon(1e-9));
  CHECK(rep.tanks_fill);
}

TEST_CASE("at rest: the tow hanging below weighs the cable's wet weight over its scope and the towfish's net weight",
          "[vehicle][hydrostatics]") {
  // configs: faired cable 9.0 N/m wet; Aurora 530 kg displacing 0.4878 m^3.
  const double fish = 530.0 - 1025.0 * 0.4878;
  for (const double length : {100.0, 300.0}) {
    const Model m = load("default.yaml", {"cable.length_m=" + std::to_string(length)});
    const AtRestReport rep = at_rest_report(m);
    CHECK(rep.tow == Approx(9.0 * length / m.env.g + fish).epsilon(1e-9));
    CHECK(rep.with_tow.mass - rep.start.mass == Approx(rep.tow).epsilon(1e-9));
    CHECK(rep.text().find("with the tow hanging below") != std::string::npos);
  }
  // Docked (zero scope): only the towfish's net weight.
  const Model docked = load("default.yaml", {"end_body.type=docked"});
  REQUIRE(docked.docked);
  CHECK(hanging_tow(docked) == Approx(fish).epsilon(1e-9));
  // ... and it is carried, not a tow to recover: in the vehicle's own states.
  const AtRestReport d = at_rest_report(docked);
  const AtRestReport alone = at_rest_report(load("default.yaml", {"end_body=null", "cable=null", "towfish=null"}));
  CHECK(d.tow == 0.0);
  CHECK(d.start.mass - alone.start.mass == Approx(fish).epsilon(1e-9));
  CHECK(d.text().find("with the tow hanging below") == std::string::npos);
  // A prescribed tow point has no vehicle to hang from.
  CHECK(hanging_tow(load("prescribed.yaml")) == 0.0);
}

TEST_CASE("towsim check prints the vehicle at rest and warns when it would sink even with its tow recovered",
          "[vehicle][cli]") {
  const std::string cfg = std::string(TOWSIM_CONFIG_DIR) + "/default.yaml";
  const auto ok = towsim_cli("check " + cfg + " --set vehicle.mass.fixed_mass_kg=4493");
  INFO(ok.out);
  CHECK(ok.code == 0);
  CHECK(ok.out.find("at rest (no way on): mast immersed ") != std::string::npos);
  CHECK(ok.out.find("warning: at rest") == std::string::npos);
  // Fuel nearly burnt and the bow tank full: with 4 618 kg of fixed mass (the calibration of 2026-12-24) it
  // sinks by 11 kg (5 686 kg against the hull's 5 366 and the mast's 309).
  const auto sinks = towsim_cli("check " + cfg + " --set vehicle.fuel.fill=0.05 --set vehicle.tanks.0.fill=1" +
                                " --set vehicle.mass.fixed_mass_kg=4618");
  INFO(sinks.out);
  CHECK(sinks.code == 0);
  CHECK(sinks.out.find("warning: at rest the vehicle would sink even with its tow recovered: 11 kg short") != std::string::npos);
}
