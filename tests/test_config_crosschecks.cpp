// Cross-key checks added after review: combinations that used to pass `towsim check` and fail later.
#include <catch2/catch.hpp>

#include "towsim/config/error.hpp"
#include "towsim/config/load_model.hpp"

namespace {

std::vector<towsim::config::Problem> problems(const std::string& rel, const std::vector<std::string>& sets) {
  try {
    (void)towsim::config::load_model_file(std::string(TOWSIM_CONFIG_DIR) + "/" + rel, sets);
  } catch (const towsim::config::ConfigError& e) {
    return e.problems();
  }
  return {};
}

bool has(const std::vector<towsim::config::Problem>& ps, const std::string& key, const std::string& text) {
  for (const auto& p : ps)
    if (p.key == key && p.message.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("cross-key checks: trim with a table, straight start at an anchor, duplicate fin names", "[config]") {
  const auto table = problems("prescribed.yaml", {"tow_point.motion=table", "tow_point.speed_kn=null", "tow_point.heading_deg=null", "tow_point.depth_m=null", "tow_point.turn=null", "tow_point.table.time_s=[0, 400]",
                                               "tow_point.table.position_m=[0, 0, 3, 2000, 0, 3]"});
  CHECK(has(table, "initial.shape", "with a table give initial.shape: straight"));
  const auto anchor = problems("oracles/catenary.yaml", {"initial.shape=straight"});
  CHECK(has(anchor, "initial.shape", "does not end at the anchor"));
  const auto fins = problems("prescribed.yaml", {"towfish.fins.1.name=fin_stbd"});
  CHECK(has(fins, "towfish.fins", "'fin_stbd' is used twice"));
  // The table's first position is the tow point's start, so the depth check uses it.
  const auto deep = problems("prescribed.yaml", {"tow_point.motion=table", "tow_point.speed_kn=null", "tow_point.heading_deg=null", "tow_point.depth_m=null", "tow_point.turn=null", "tow_point.table.time_s=[0, 400]",
                                              "tow_point.table.position_m=[0, 0, 50, 2000, 0, 50]",
                                              "initial.shape=straight", "towfish.control.depth_setpoint_m=290"});
  CHECK(deep.empty());
  // The table gives the motion: a speed, heading or start depth beside it is refused, not ignored.
  const auto speed = problems("prescribed.yaml", {"tow_point.motion=table", "tow_point.table.time_s=[0, 400]",
                                               "tow_point.table.position_m=[0, 0, 3, 2000, 0, 3]", "initial.shape=straight"});
  CHECK(has(speed, "tow_point.speed_kn", "unknown key under motion: table"));
  CHECK(has(speed, "tow_point.heading_deg", "unknown key under motion: table"));
}
