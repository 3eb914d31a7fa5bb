// The towsim command line: trim --json, check on bad input, and run writing a readable HDF5 file.
#include <catch2/catch.hpp>
#include <array>
#include <cstdio>
#include <filesystem>
#include <sys/wait.h>

#include "towsim/io/h5_file.hpp"

#include "support.hpp"

namespace {

using Result = towsim::test::CliResult;
const auto sh = [](const std::string& args, int seconds = 30) { return towsim::test::towsim_cli(args, seconds); };

std::string cfg(const std::string& rel) { return std::string(TOWSIM_CONFIG_DIR) + "/" + rel; }

}  // namespace

TEST_CASE("towsim trim --json prints the steady state", "[cli]") {
  const Result r = sh("trim " + cfg("oracles/steady_tow_1000m.yaml") + " --json");
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("\"tension_top_N\": 12111.9"));
  CHECK_THAT(r.out, Catch::Contains("\"layback_m\": 928.2"));
  CHECK_THAT(r.out, Catch::Contains("\"cable_top_angle_deg\": 15.12"));
  const Result f = sh("trim " + cfg("default.yaml") + " --json");
  REQUIRE(f.code == 0);
  CHECK_THAT(f.out, Catch::Contains("\"towfish_depth_m\": 100"));
  CHECK_THAT(f.out, Catch::Contains("\"wing\": "));
}

TEST_CASE("towsim check and trim fail with the error text on bad input", "[cli]") {
  const Result bad = sh("check " + cfg("default.yaml") + " --set cable.diameter_m=-1");
  CHECK(bad.code == 2);
  CHECK_THAT(bad.out, Catch::Contains("--set: key 'cable.diameter_m' = '-1': must be > 0"));
  const Result deep = sh("trim " + cfg("default.yaml") + " --set towfish.control.depth_setpoint_m=240");
  CHECK(deep.code == 4);
  CHECK_THAT(deep.out, Catch::Contains("cannot be reached"));
  // Beyond the cable's reach: found by check itself, and unreachable (4) rather than malformed (2).
  const Result out_of_reach = sh("check " + cfg("default.yaml") + " --set towfish.control.depth_setpoint_m=400");
  CHECK(out_of_reach.code == 4);
  CHECK_THAT(out_of_reach.out, Catch::Contains("deeper than the tow point depth plus the cable scope"));
  CHECK(sh("check " + cfg("default.yaml")).code == 0);
  CHECK(sh("run --help").code == 0);
}

TEST_CASE("towsim run writes time histories with units, the config and the version", "[cli][h5]") {
  const towsim::test::TempDir d("cli-run");  // removed with what is in it, also when a REQUIRE stops the test
  const auto out = d.path / "run.h5";
  const Result r = sh("run " + cfg("default.yaml") + " --set simulation.duration_s=5 -o " + out.string());
  REQUIRE(r.code == 0);
  auto f = towsim::io::H5File::open_read(out.string());
  CHECK(f.attr_string("/", "version") == TOWSIM_VERSION);
  CHECK(f.attr_string("/", "status") == "ok");
  CHECK(f.attr_string("/history/time", "units") == "s");
  CHECK(f.attr_string("/history/tension_top", "units") == "N");
  CHECK(f.attr_string("/history/deflection_wing", "units") == "rad");
  const auto t = f.read_doubles("/history/time");
  CHECK(t.size() == 51);  // 10 Hz over 5 s, both ends
  const auto depth = f.read_doubles("/history/depth");
  CHECK(depth.back() == Approx(100.0).margin(0.01));
  CHECK_THAT(f.read_strings("/config").at(0), Catch::Contains("depth_setpoint_m"));
  std::vector<std::size_t> dims;
  (void)f.read_doubles("/shapes/down", &dims);
  CHECK(dims == std::vector<std::size_t>{1, 51});
}

// A run that stops early is said to, by its exit code (3), its line and its file; its wall time covers only
// the part it simulated, so it prints no real-time factor (a speed figure counts only for a run that ended
// ok). The default's towfish rolls 0.93 deg in the turn, past a limit of 0.5 deg.
TEST_CASE("towsim run of a run that loses control exits 3, says where, and prints no speed figure", "[cli][status]") {
  const towsim::test::TempDir d("cli-lost");
  const auto out = d.path / "lost.h5";
  const Result r = sh("run " + cfg("default.yaml") + " --set limits.towfish_roll_deg=0.5 -o " + out.string(), 60);
  CHECK(r.code == 3);
  CHECK_THAT(r.out, Catch::Contains("lost control at t = "));
  CHECK_THAT(r.out, Catch::Contains("no speed figure"));
  CHECK_THAT(r.out, !Catch::Contains("x real time"));
  auto f = towsim::io::H5File::open_read(out.string());
  CHECK(f.attr_string("/", "status") == "lost_control");
  const Result ok = sh("run " + cfg("default.yaml") + " --set simulation.duration_s=5 -o " + out.string());
  CHECK(ok.code == 0);
  CHECK_THAT(ok.out, Catch::Contains("x real time"));
}
