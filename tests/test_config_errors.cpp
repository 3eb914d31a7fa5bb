// Config validation: one test case per class of bad input. Each checks that the ConfigError names the file,
// the line (in the text that holds the bad value), the dotted key path, the value and the rule broken.
// Test cases tagged [!mayfail] pin down loader defects found while writing these tests (see their comments);
// they report their failures but do not fail the run, and pass silently once the loader is fixed.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "towsim/config/error.hpp"
#include "towsim/config/load_model.hpp"

namespace fs = std::filesystem;
using towsim::config::ConfigError;
using towsim::config::load_model_file;
using towsim::config::load_model_string;
using towsim::config::Problem;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

const std::string kConfigDir = TOWSIM_CONFIG_DIR;
// Inline documents are "located" in the configs directory so that their includes resolve.
const std::string kInline = kConfigDir + "/inline-test.yaml";

// 1-based line of the only occurrence of `needle` in `text` (fails the test if it is absent or repeated).
int line_of(const std::string& text, const std::string& needle) {
  const auto pos = text.find(needle);
  INFO("needle: " << needle);
  REQUIRE(pos != std::string::npos);
  REQUIRE(text.find(needle, pos + 1) == std::string::npos);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

std::string dump(const std::vector<Problem>& ps) {
  std::string s;
  for (const auto& p : ps) s += "\n  " + p.str() + "  [line " + std::to_string(p.line) + "]";
  return s;
}

template <class F>
std::vector<Problem> problems_of(F&& load) {
  try {
    load();
  } catch (const ConfigError& e) {
    REQUIRE(!e.problems().empty());
    // what() lists every problem.
    for (const auto& p : e.problems()) CHECK_THAT(std::string(e.what()), Contains(p.str()));
    return e.problems();
  }
  FAIL("expected a ConfigError, but the configuration loaded");
  return {};
}

std::vector<Problem> problems_of_text(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  return problems_of([&] { (void)load_model_string(yaml, kInline, overrides); });
}

std::vector<Problem> problems_of_file(const std::string& path, const std::vector<std::string>& overrides = {}) {
  return problems_of([&] { (void)load_model_file(path, overrides); });
}

// The only problem at `key` (fails if there is none or more than one).
Problem at(const std::vector<Problem>& ps, const std::string& key) {
  INFO("key: " << key << "; problems:" << dump(ps));
  const Problem* found = nullptr;
  int n = 0;
  for (const auto& p : ps)
    if (p.key == key) {
      found = &p;
      ++n;
    }
  REQUIRE(n == 1);
  return *found;
}

// Checks file, line, key, value and a fragment of the message of the problem at `key`.
void check(const std::vector<Problem>& ps, const std::string& key, const std::string& file, int line,
           const std::string& value, const std::string& message_part) {
  const Problem p = at(ps, key);
  INFO("problem: " << p.str() << " [line " << p.line << "]");
  CHECK(p.file == file);
  CHECK(p.line == line);
  CHECK(p.key == key);
  CHECK(p.value == value);
  CHECK_THAT(p.message, Contains(message_part));
}

// A scratch directory, removed at the end of the test.
struct TempDir {
  fs::path path;
  TempDir() {
    std::random_device rd;
    path = fs::temp_directory_path() / ("towsim-config-test-" + std::to_string(rd()) + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = path / name;
    std::ofstream(p) << text;
    return p.lexically_normal().string();
  }
};

// A complete, valid sphere case with the cable written out in full (no include).
const std::string kSphereCase = R"(name: sphere-case
cable:
  length_m: 100
  links: 10
  diameter_m: 0.0173
  mass_kg_m: 1.12
  wet_weight_N_m: 8.89
  added_mass_kg_m: 0.24
  loading: {law: bare, normal_drag_coeff: 1.5, tangential_drag_coeff: 0.01}
end_body:
  type: sphere
  sphere:
    mass_kg: 1135
    added_mass_kg: 107
    wet_weight_N: 6686.35
    drag_coeff: 0.77
    diameter_m: 0.736
tow_point: {motion: straight, speed_m_s: 1.0}
simulation: {duration_s: 10, integrator: rk4, step_s: 0.01}
)";

// Replaces the only occurrence of `from` in `text` by `to`.
std::string edit(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  REQUIRE(pos != std::string::npos);
  REQUIRE(text.find(from, pos + 1) == std::string::npos);
  return text.replace(pos, from.size(), to);
}

}  // namespace

TEST_CASE("config: the sphere baseline used below is valid", "[config]") {
  REQUIRE_NOTHROW(load_model_string(kSphereCase, kInline));
  const auto m = load_model_string(kSphereCase, kInline);
  CHECK(m.name == "sphere-case");
  CHECK(m.cable.links() == 10);
}

TEST_CASE("config: valid configurations load (default.yaml and every oracle)", "[config]") {
  SECTION("prescribed.yaml") {
    const auto m = load_model_file(kConfigDir + "/prescribed.yaml");
    CHECK(m.name == "prescribed-aurora-turn");
    CHECK(m.cable.links() == 50);
    CHECK(m.bottom.towfish.control.depth_setpoint == Approx(100.0));
  }
  SECTION("configs/oracles/*.yaml") {
    int n = 0;
    for (const auto& entry : fs::directory_iterator(kConfigDir + "/oracles")) {
      if (entry.path().extension() != ".yaml") continue;
      ++n;
      INFO("oracle: " << entry.path().string());
      try {
        const auto m = load_model_file(entry.path().string());
        CHECK_THAT(m.name, StartsWith("oracle-"));
        CHECK(m.cable.links() >= 1);
      } catch (const ConfigError& e) {
        FAIL("valid oracle rejected: " << e.what());
      }
    }
    CHECK(n >= 5);
  }
}

TEST_CASE("config: unknown (misspelt) keys are reported with file and key path", "[config]") {
  const std::string text = R"(titel: misspelt top-level key
cable:
  include: cables/bare-17mm.yaml
  length_m: 100
  links: 10
  diamter_m: 0.02
end_body: {type: towfish}
towfish:
  include: vehicles/aurora.yaml
  hull:
    diamter_m: 0.5
  control: {depth_setpoint_m: 40}
tow_point: {motion: straight, speed_m_s: 1.0}
simulation: {duration_s: 10}
)";
  const auto ps = problems_of_text(text);
  INFO(dump(ps));
  CHECK(ps.size() == 3);
  for (const std::string key : {"titel", "cable.diamter_m", "towfish.hull.diamter_m"}) {
    const Problem p = at(ps, key);
    CHECK(p.file == kInline);
    CHECK_THAT(p.message, Contains("unknown key"));
  }
  // The line of each misspelt key is checked in the [!mayfail] test "known bug: unknown keys lose their line".
}

TEST_CASE("config: wrong types (string for number, scalar for mapping, 2 numbers for 3)", "[config]") {
  const std::string text = R"(environment: calm
cable:
  include: cables/bare-17mm.yaml
  length_m: 100
  links: 10
  diameter_m: thick
end_body: {type: towfish}
towfish:
  include: vehicles/aurora.yaml
  cg_m: [0.0, 0.04]
  tow_point_m: [0.05, aft, -0.35]
  control: {depth_setpoint_m: 40, enabled: maybe}
tow_point: {motion: straight, speed_m_s: 1.0}
simulation: {duration_s: 10}
)";
  const auto ps = problems_of_text(text);
  INFO(dump(ps));
  CHECK(ps.size() == 5);
  check(ps, "cable.diameter_m", kInline, line_of(text, "thick"), "thick", "must be a number");
  check(ps, "environment", kInline, line_of(text, "calm"), "calm", "must be a mapping");
  check(ps, "towfish.cg_m", kInline, line_of(text, "cg_m"), "(sequence)", "must be a list of 3 numbers");
  check(ps, "towfish.tow_point_m.1", kInline, line_of(text, "aft"), "aft", "must be a number");
  check(ps, "towfish.control.enabled", kInline, line_of(text, "maybe"), "maybe", "must be true or false");
}

TEST_CASE("config: missing required keys", "[config]") {
  SECTION("cable.diameter_m absent") {
    const auto ps = problems_of_text(edit(kSphereCase, "  diameter_m: 0.0173\n", ""));
    INFO(dump(ps));
    REQUIRE(ps.size() == 1);
    const Problem p = at(ps, "cable.diameter_m");
    CHECK(p.file == kInline);
    CHECK(p.value.empty());
    CHECK_THAT(p.message, Contains("required key is missing") && Contains("a number"));
  }
  SECTION("end_body.sphere.mass_kg absent and the simulation section absent") {
    std::string text = edit(kSphereCase, "    mass_kg: 1135\n", "");
    text = edit(text, "simulation: {duration_s: 10, integrator: rk4, step_s: 0.01}\n", "");
    const auto ps = problems_of_text(text);
    INFO(dump(ps));
    // A missing section also reports each of its required keys.
    REQUIRE(ps.size() == 3);
    const Problem mass = at(ps, "end_body.sphere.mass_kg");
    CHECK(mass.file == kInline);
    CHECK(mass.value.empty());
    CHECK_THAT(mass.message, Contains("required key is missing"));
    const Problem sim = at(ps, "simulation");
    CHECK(sim.file == kInline);
    CHECK_THAT(sim.message, Contains("required key is missing") && Contains("a mapping"));
    const Problem duration = at(ps, "simulation.duration_s");
    CHECK(duration.file == kInline);
    CHECK_THAT(duration.message, Contains("required key is missing") && Contains("a number"));
  }
  SECTION("a required key missing from a towfish") {
    TempDir dir;
    const std::string fish = dir.write("fish.yaml", R"(mass_kg: 530
displaced_volume_m3: 0.4878
cg_m: [0.0, 0.0, 0.04]
added_mass: {surge_kg: 22, sway_kg: 460, heave_kg: 770, roll_kg_m2: 150, pitch_kg_m2: 720, yaw_kg_m2: 600}
tow_point_m: [0.05, 0.0, -0.35]
)");
    const std::string main = dir.write("main.yaml", R"(cable:
  diameter_m: 0.0173
  mass_kg_m: 1.12
  wet_weight_N_m: 8.89
  added_mass_kg_m: 0.24
  loading: {law: bare, normal_drag_coeff: 1.5, tangential_drag_coeff: 0.01}
  length_m: 100
  links: 10
end_body: {type: towfish}
towfish: {include: fish.yaml}
tow_point: {motion: straight, speed_m_s: 1.0}
simulation: {duration_s: 10}
)");
    const auto ps = problems_of_file(main);
    INFO(dump(ps));
    // inertia, hull, wing, fin and control are all missing from fish.yaml (and from main.yaml's towfish:)
    for (const std::string key :
         {"towfish.inertia_kg_m2", "towfish.hull", "towfish.wing", "towfish.fin", "towfish.control"}) {
      const Problem p = at(ps, key);
      CHECK(p.file == main);  // the key belongs to the `towfish:` mapping of main.yaml
      CHECK_THAT(p.message, Contains("required key is missing"));
    }
  }
}

TEST_CASE("config: out of range / non-physical values", "[config]") {
  SECTION("negative length, negative diameter, zero mass") {
    std::string text = edit(kSphereCase, "length_m: 100", "length_m: -250");
    text = edit(text, "diameter_m: 0.0173", "diameter_m: -0.01");
    text = edit(text, "mass_kg: 1135", "mass_kg: 0");
    const auto ps = problems_of_text(text);
    INFO(dump(ps));
    CHECK(ps.size() == 3);
    check(ps, "cable.length_m", kInline, line_of(text, "-250"), "-250", "must be > 0");
    check(ps, "cable.diameter_m", kInline, line_of(text, "-0.01"), "-0.01", "must be > 0");
    check(ps, "end_body.sphere.mass_kg", kInline, line_of(text, "mass_kg: 0"), "0", "must be > 0");
  }
  SECTION("a stall angle of 95 deg, links out of range") {
    const std::string text = R"(cable: {include: cables/bare-17mm.yaml, length_m: 100, links: 0}
end_body: {type: towfish}
towfish:
  include: vehicles/aurora.yaml
  wing:
    stall_angle_deg: 95
  control: {depth_setpoint_m: 40}
tow_point: {motion: straight, speed_m_s: 1.0}
simulation: {duration_s: 10}
)";
    const auto ps = problems_of_text(text);
    INFO(dump(ps));
    CHECK(ps.size() == 2);
    check(ps, "towfish.wing.stall_angle_deg", kInline, line_of(text, "95"), "95", "must be in (0, 90)");
    check(ps, "cable.links", kInline, 1, "0", "must be in [1, 100000]");
  }
  SECTION("set points above the surface: a towfish in the air, a tow vehicle's hull through the surface") {
    const std::string cfg = kConfigDir + "/default.yaml";
    const auto fish = problems_of_file(cfg, {"towfish.control.depth_setpoint_m=-10"});
    INFO(dump(fish));
    check(fish, "towfish.control.depth_setpoint_m", "--set", 0, "-10", "must be > 0");
    const auto hull = problems_of_file(cfg, {"vehicle.control.depth_setpoint_m=0.3"});
    INFO(dump(hull));
    REQUIRE(hull.size() == 1);
    check(hull, "vehicle.control.depth_setpoint_m", "--set", 0, "0.3", "must be at least the hull's radius (0.5 m)");
    CHECK_NOTHROW(load_model_file(cfg, {"vehicle.control.depth_setpoint_m=0.5"}));
    // Nor below the depth where the mast's top goes under: its 4.5 m stand on the hull's top (0.5 m above the
    // axis), so at zero pitch the top is at the surface for a 5.0 m set point. A deeper one was accepted, and
    // the trim found a balance fully submerged and then refused it.
    const auto deep = problems_of_file(cfg, {"vehicle.control.depth_setpoint_m=5.1"});
    INFO(dump(deep));
    REQUIRE(deep.size() == 1);
    check(deep, "vehicle.control.depth_setpoint_m", "--set", 0, "5.1",
          "puts the mast's top 0.1 m under water, beyond vehicle.limits.mast_top_depth_m 0");
    CHECK(deep[0].infeasible);
    CHECK_NOTHROW(load_model_file(cfg, {"vehicle.control.depth_setpoint_m=5.0"}));
    CHECK_NOTHROW(load_model_file(cfg, {"vehicle.control.depth_setpoint_m=6", "vehicle.limits.mast_top_depth_m=1.0"}));
    // The towfish's top fin (centre 0.37 m above its origin) would break the surface at 0.3 m.
    const std::string shallow = kConfigDir + "/prescribed.yaml";
    const auto fin = problems_of_file(shallow, {"towfish.control.depth_setpoint_m=0.3", "cable.length_m=20", "cable.links=10"});
    INFO(dump(fin));
    REQUIRE(fin.size() == 1);
    check(fin, "towfish.control.depth_setpoint_m", "--set", 0, "0.3", "must be at least the height of fin_top's centre above the origin (0.37 m)");
    CHECK_NOTHROW(load_model_file(shallow, {"towfish.control.depth_setpoint_m=0.5", "cable.length_m=20", "cable.links=10"}));
  }
}

TEST_CASE("config: invalid choices", "[config]") {
  std::string text = edit(kSphereCase, "law: bare", "law: rope");
  text = edit(text, "integrator: rk4,", "integrator: euler,");
  const auto ps = problems_of_text(text);
  INFO(dump(ps));
  CHECK(ps.size() == 2);
  check(ps, "cable.loading.law", kInline, line_of(text, "rope"), "rope", "must be one of: bare, faired");
  check(ps, "simulation.integrator", kInline, line_of(text, "euler"), "euler", "must be one of: rk4, dopri5");
}

TEST_CASE("config: cross-key consistency", "[config]") {
  SECTION("towfish depth set point below tow depth + scope, from a --set override on default.yaml") {
    const auto ps = problems_of_file(kConfigDir + "/prescribed.yaml", {"towfish.control.depth_setpoint_m=400"});
    INFO(dump(ps));
    REQUIRE(ps.size() == 1);
    // default.yaml: 250 m of cable from a tow point 3 m deep reaches 253 m at most.
    check(ps, "towfish.control.depth_setpoint_m", "--set", 0, "400", "deeper than the tow point depth plus the cable scope");
    CHECK_THAT(ps[0].message, Contains("253"));
    CHECK(ps[0].infeasible);  // a set point out of reach: a study's `infeasible` case, exit 4 on the command line
    CHECK(ConfigError(ps).infeasible());
    std::vector<Problem> mixed = ps;
    mixed.push_back({"f.yaml", 1, "cable.links", "-1", "must be at least 1"});
    CHECK_FALSE(ConfigError(mixed).infeasible());
  }
  SECTION("towfish depth set point below tow depth + scope, in the YAML text") {
    const std::string text = R"(cable: {include: cables/bare-17mm.yaml, length_m: 100, links: 10}
end_body: {type: towfish}
towfish:
  include: vehicles/aurora.yaml
  control:
    depth_setpoint_m: 400
tow_point: {motion: straight, speed_m_s: 1.0, depth_m: 3}
simulation: {duration_s: 10}
)";
    const auto ps = problems_of_text(text);
    INFO(dump(ps));
    REQUIRE(ps.size() == 1);
    check(ps, "towfish.control.depth_setpoint_m", kInline, line_of(text, "400"), "400",
          "deeper than the tow point depth plus the cable scope");
    CHECK_THAT(ps[0].message, Contains("103"));
    // At the limit it loads.
    REQUIRE_NOTHROW(load_model_string(text, kInline, {"towfish.control.depth_setpoint_m=103"}));
  }
  SECTION("both speed_kn and speed_m_s") {
    const std::string text = edit(kSphereCase, "speed_m_s: 1.0}", "speed_kn: 6, speed_m_s: 3.084}");
    const auto ps = problems_of_text(text);
    INFO(dump(ps));
    const auto it = std::find_if(ps.begin(), ps.end(),
                                 [](const Problem& p) { return p.message.find("exactly one of") != std::string::npos; });
    REQUIRE(it != ps.end());
    CHECK(it->file == kInline);
    CHECK(it->line == line_of(text, "speed_kn"));
    CHECK(it->key == "tow_point.speed_m_s");
    CHECK(it->value == "3.084");
    CHECK_THAT(it->message, Contains("give exactly one of speed_kn and speed_m_s"));
    // That no second, spurious problem is reported is checked in the [!mayfail] test below.
  }
  SECTION("neither speed_kn nor speed_m_s") {
    const std::string text = edit(kSphereCase, "speed_m_s: 1.0}", "heading_deg: 0}");
    const auto ps = problems_of_text(text);
    INFO(dump(ps));
    REQUIRE(ps.size() == 1);
    const Problem p = at(ps, "tow_point.speed_kn");
    CHECK(p.file == kInline);
    // (the value of this absent key should be empty: see the [!mayfail] test "absent keys get the value '(null)'")
    CHECK_THAT(p.message, Contains("give exactly one of speed_kn and speed_m_s"));
  }
}

TEST_CASE("config: several errors in one document are all reported at once", "[config]") {
  std::string text = edit(kSphereCase, "links: 10", "links: many");
  text = edit(text, "law: bare", "law: rope");
  text = edit(text, "drag_coeff: 0.77", "drag_coeff: -0.77\n    colour: yellow");
  text = edit(text, "simulation: {duration_s: 10, integrator: rk4, step_s: 0.01}", "simulation: {integrator: rk4, step_s: 0}");
  const auto ps = problems_of_text(text);
  INFO(dump(ps));
  CHECK(ps.size() >= 3);
  CHECK(ps.size() == 6);
  check(ps, "cable.links", kInline, line_of(text, "many"), "many", "must be an integer");
  check(ps, "cable.loading.law", kInline, line_of(text, "rope"), "rope", "must be one of");
  check(ps, "end_body.sphere.drag_coeff", kInline, line_of(text, "-0.77"), "-0.77", "must be >= 0");
  check(ps, "simulation.step_s", kInline, line_of(text, "step_s: 0"), "0", "must be > 0");
  const Problem colour = at(ps, "end_body.sphere.colour");
  CHECK(colour.file == kInline);
  CHECK_THAT(colour.message, Contains("unknown key"));
  const Problem duration = at(ps, "simulation.duration_s");
  CHECK(duration.file == kInline);
  CHECK_THAT(duration.message, Contains("required key is missing"));
}

TEST_CASE("config: errors inside an included file name the included file and its line", "[config]") {
  TempDir dir;
  const std::string part_text = R"(# a cable with two faults
diameter_m: -0.02
mass_kg_m: 1.12
wet_weight_N_m: 8.89
added_mass_kg_m: 0.24
colour: yellow
loading:
  law: bare
  normal_drag_coeff: lots
  tangential_drag_coeff: 0.01
)";
  fs::create_directories(dir.path / "cables");
  const std::string part = dir.write("cables/part.yaml", part_text);
  const std::string main_text = R"(cable:
  include: cables/part.yaml
  length_m: -100
  links: 10
end_body: {type: none}
tow_point: {motion: straight, speed_m_s: 1.0}
simulation: {duration_s: 10}
)";
  const std::string main = dir.write("main.yaml", main_text);

  SECTION("via load_model_file") {
    const auto ps = problems_of_file(main);
    INFO(dump(ps));
    CHECK(ps.size() == 4);
    check(ps, "cable.diameter_m", part, line_of(part_text, "-0.02"), "-0.02", "must be > 0");
    check(ps, "cable.loading.normal_drag_coeff", part, line_of(part_text, "lots"), "lots", "must be a number");
    const Problem colour = at(ps, "cable.colour");
    CHECK(colour.file == part);
    CHECK_THAT(colour.message, Contains("unknown key"));
    // The including file's own bad value still names the including file.
    check(ps, "cable.length_m", main, line_of(main_text, "-100"), "-100", "must be > 0");
  }
  SECTION("via load_model_string named in the directory") {
    const auto ps = problems_of([&] { (void)load_model_string(main_text, main); });
    INFO(dump(ps));
    check(ps, "cable.diameter_m", part, line_of(part_text, "-0.02"), "-0.02", "must be > 0");
  }
  SECTION("nested includes: an include inside an included file") {
    const std::string outer = dir.write("cables/outer.yaml", "include: part.yaml\nlength_m: 100\nlinks: 10\n");
    const std::string top = dir.write("top.yaml", R"(cable: {include: cables/outer.yaml}
end_body: {type: none}
tow_point: {motion: straight, speed_m_s: 1.0}
simulation: {duration_s: 10}
)");
    const auto ps = problems_of_file(top);
    INFO(dump(ps));
    CHECK(ps.size() == 3);
    check(ps, "cable.diameter_m", part, line_of(part_text, "-0.02"), "-0.02", "must be > 0");
    CHECK(at(ps, "cable.colour").file == part);
    (void)outer;
  }
  SECTION("an include that cannot be opened names the including file, its line and the path") {
    const std::string bad = dir.write("bad.yaml", "name: b\ncable: {include: cables/nowhere.yaml}\n");
    const auto ps = problems_of_file(bad);
    INFO(dump(ps));
    REQUIRE(ps.size() == 1);
    CHECK(ps[0].file == bad);
    CHECK(ps[0].line == 2);  // (0, no line, until 2026-12-25)
    CHECK(ps[0].value == (dir.path / "cables/nowhere.yaml").lexically_normal().string());
    CHECK_THAT(ps[0].message, Contains("cannot open the configuration file (not found)"));
  }
}

TEST_CASE("config: --set overrides", "[config]") {
  const std::string def = kConfigDir + "/prescribed.yaml";
  SECTION("a bad override value is reported with file --set") {
    const auto ps = problems_of_file(def, {"cable.links=-3"});
    INFO(dump(ps));
    REQUIRE(ps.size() == 1);
    check(ps, "cable.links", "--set", 0, "-3", "must be in [1, 100000]");
  }
  SECTION("an override of the wrong type, and one that adds an unknown key") {
    const auto ps = problems_of_file(def, {"cable.length_m=long", "cable.diamter_m=0.02"});
    INFO(dump(ps));
    REQUIRE(ps.size() == 2);
    check(ps, "cable.length_m", "--set", 0, "long", "must be a number");
    const Problem p = at(ps, "cable.diamter_m");
    CHECK(p.file == "--set");
    CHECK(p.line == 0);
    CHECK_THAT(p.message, Contains("unknown key"));
  }
  SECTION("a malformed override without '=' is rejected") {
    for (const std::string bad : {"cable.links", "=3"}) {
      const auto ps = problems_of_file(def, {bad});
      INFO(dump(ps));
      REQUIRE(ps.size() == 1);
      CHECK(ps[0].file == "--set");
      CHECK(ps[0].line == 0);
      CHECK(ps[0].key == bad);
      CHECK_THAT(ps[0].message, Contains("expected key.path=value"));
    }
  }
  SECTION("a good override is applied") {
    const auto m = load_model_file(def, {"cable.links=20", "towfish.control.depth_setpoint_m=50"});
    CHECK(m.cable.links() == 20);
    CHECK(m.bottom.towfish.control.depth_setpoint == Approx(50.0));
  }
}

TEST_CASE("config: YAML syntax errors report the file and line", "[config]") {
  SECTION("inline text") {
    const std::string text = "cable:\n  length_m: 100\n  links: [10\nend_body: {type: none}\n";
    const auto ps = problems_of_text(text);
    INFO(dump(ps));
    REQUIRE(ps.size() == 1);
    CHECK(ps[0].file == kInline);
    CHECK(ps[0].line == 4);  // yaml-cpp notices the unclosed '[' at the next line
    CHECK(ps[0].key == "(document)");
    CHECK_THAT(ps[0].message, Contains("YAML syntax error"));
  }
  SECTION("a bad indentation") {
    const std::string text = "cable:\n  length_m: 100\n links: 10\n";
    const auto ps = problems_of_text(text);
    INFO(dump(ps));
    REQUIRE(ps.size() == 1);
    CHECK(ps[0].file == kInline);
    CHECK(ps[0].line == 3);
    CHECK_THAT(ps[0].message, Contains("YAML syntax error"));
  }
  SECTION("inside an included file") {
    TempDir dir;
    const std::string part = dir.write("part.yaml", "diameter_m: 0.0173\nloading: {law: bare\nmass_kg_m: 1.0\n");
    const std::string main = dir.write("main.yaml", "cable: {include: part.yaml}\n");
    const auto ps = problems_of_file(main);
    INFO(dump(ps));
    REQUIRE(ps.size() == 1);
    CHECK(ps[0].file == part);
    CHECK(ps[0].line >= 2);
    CHECK(ps[0].line <= 4);
    CHECK_THAT(ps[0].message, Contains("YAML syntax error"));
  }
}

// ---------------------------------------------------------------------------------------------------------
// Regression tests for loader defects found in review: each failed before its fix. The comments above
// each one describe the defect as it was.

// Source::resolve (source.cpp) rebuilds every mapping with `out[key] = ...`, so the key nodes of the
// resolved tree are new nodes without a position; Section::finish (reader.cpp) then reports every unknown
// key with line 0. The misspelt key's line is known (it is in the source text).
TEST_CASE("config: regression: unknown keys lose their line", "[config][regression]") {
  const std::string text = edit(kSphereCase, "  links: 10\n", "  links: 10\n  diamter_m: 0.02\n");
  const auto ps = problems_of_text(text);
  INFO(dump(ps));
  REQUIRE(ps.size() == 1);
  CHECK(ps[0].key == "cable.diamter_m");
  CHECK(ps[0].line == line_of(text, "diamter_m"));
}

// The same rebuilt mappings carry no position, so a missing key (reported at its mapping by
// Section::missing, reader.cpp) gets line 0 although the mapping that lacks it has a line.
TEST_CASE("config: regression: missing keys have no line", "[config][regression]") {
  const std::string text = edit(kSphereCase, "    mass_kg: 1135\n", "");
  const auto ps = problems_of_text(text);
  INFO(dump(ps));
  REQUIRE(ps.size() == 1);
  CHECK(ps[0].key == "end_body.sphere.mass_kg");
  CHECK(ps[0].line > 0);
}

// read_tow_point (load_model.cpp) reports both speeds, then reads only speed_kn, so Section::finish also
// reports speed_m_s as an "unknown key" - a wrong second message for a key that is spelt correctly.
TEST_CASE("config: regression: both speeds also give a spurious unknown-key error", "[config][regression]") {
  const std::string text = edit(kSphereCase, "speed_m_s: 1.0}", "speed_kn: 6, speed_m_s: 3.084}");
  const auto ps = problems_of_text(text);
  INFO(dump(ps));
  CHECK(ps.size() == 1);
  for (const auto& p : ps) CHECK_THAT(p.message, !Contains("unknown key"));
}

// Section::problem (reader.cpp) passes YAML::Node() for a key that is absent, and scalar_text turns that
// (a valid Null node, not an invalid one) into "(null)": cross-key problems at absent keys read
// "key 'tow_point.speed_kn' = '(null)'" instead of carrying no value.
TEST_CASE("config: regression: absent keys get the value '(null)'", "[config][regression]") {
  const std::string text = edit(kSphereCase, "speed_m_s: 1.0}", "heading_deg: 0}");
  const auto ps = problems_of_text(text);
  INFO(dump(ps));
  REQUIRE(ps.size() == 1);
  CHECK(ps[0].key == "tow_point.speed_kn");
  CHECK(ps[0].value.empty());
  CHECK_THAT(ps[0].str(), !Contains("(null)"));
}

// Replacing an included mapping by a scalar (towfish.added_mass: 3 over aurora.yaml's added_mass mapping)
// leaves the included file's entries for towfish.added_mass.* in Source's file map, and Section::sub returns
// an empty mapping after "must be a mapping", so six follow-on "required key is missing" problems are
// reported against configs/vehicles/aurora.yaml, a file that does hold those keys.
TEST_CASE("config: regression: a mapping replaced by a scalar blames the included file", "[config][regression]") {
  const std::string text = R"(cable: {include: cables/bare-17mm.yaml, length_m: 100, links: 10}
end_body: {type: towfish}
towfish:
  include: vehicles/aurora.yaml
  added_mass: 3
  control: {depth_setpoint_m: 40}
tow_point: {motion: straight, speed_m_s: 1.0}
simulation: {duration_s: 10}
)";
  const auto ps = problems_of_text(text);
  INFO(dump(ps));
  check(ps, "towfish.added_mass", kInline, line_of(text, "added_mass: 3"), "3", "must be a mapping");
  for (const auto& p : ps) CHECK(p.file == kInline);
}

// source.hpp documents "mappings merge recursively", but Source::resolve (source.cpp) merges one level:
// `control: {depth: {kp: 0.5}}` over aurora.yaml replaces the whole control.depth mapping, silently dropping
// ki = 0.002, kd = 0.05 and integrator_limit_deg = 15 (they fall back to 0, 0 and 30 deg).
TEST_CASE("config: regression: included mappings merge only one level deep", "[config][regression]") {
  const std::string text = R"(cable: {include: cables/bare-17mm.yaml, length_m: 100, links: 10}
end_body: {type: towfish}
towfish:
  include: vehicles/aurora.yaml
  control: {depth_setpoint_m: 40, depth: {kp: 0.5}}
tow_point: {motion: straight, speed_m_s: 1.0}
simulation: {duration_s: 10}
)";
  const auto m = load_model_string(text, kInline);
  CHECK(m.bottom.towfish.control.depth.kp == Approx(0.5));
  CHECK(m.bottom.towfish.control.depth.ki == Approx(0.002));
  CHECK(m.bottom.towfish.control.depth.kd == Approx(0.05));
}

TEST_CASE("config: esdirk3 is the default integrator, and keys it would not use are refused", "[config]") {
  // The sphere case without an integrator line: esdirk3, with its default tolerances and largest step.
  const std::string text = edit(kSphereCase, "simulation: {duration_s: 10, integrator: rk4, step_s: 0.01}",
                                "simulation: {duration_s: 10}");
  const towsim::Model m = load_model_string(text, kInline);
  CHECK(m.sim.method == towsim::Simulation::Method::esdirk3);
  CHECK(m.sim.rel_tol == 1e-4);
  CHECK(m.sim.abs_tol == 1e-6);
  CHECK(m.sim.max_step == 5.0);
  // A step for it would be ignored: an error, at the key, saying what to give instead.
  const std::string stepped = edit(kSphereCase, "integrator: rk4, ", "");
  auto ps = problems_of_text(stepped);
  REQUIRE(ps.size() == 1);
  check(ps, "simulation.step_s", kInline, line_of(stepped, "step_s: 0.01"), "0.01", "esdirk3 (the default integrator) chooses its own steps");
  CHECK_THAT(ps[0].message, Contains("integrator: rk4"));
  // Named by the user, esdirk3 is not called the default.
  ps = problems_of_text(kSphereCase, {"simulation.integrator=esdirk3"});
  REQUIRE(ps.size() == 1);
  CHECK_THAT(ps[0].message, Contains("esdirk3 chooses its own steps") && !Contains("default integrator"));
  // jacobian_refresh_steps belongs to ros2 alone.
  ps = problems_of_text(kSphereCase, {"simulation.jacobian_refresh_steps=4"});
  REQUIRE(ps.size() == 1);
  CHECK(ps[0].key == "simulation.jacobian_refresh_steps");
  CHECK_THAT(ps[0].message, Contains("ros2 only"));
  CHECK_NOTHROW(load_model_string(kSphereCase, kInline, {"simulation.integrator=ros2", "simulation.jacobian_refresh_steps=4"}));
  // Removing the key switches a fixed-step configuration to the default.
  CHECK(load_model_string(kSphereCase, kInline, {"simulation.integrator=null", "simulation.step_s=null"}).sim.method ==
        towsim::Simulation::Method::esdirk3);
}

// A required key missing from a section that includes a part file and is calibrated named the calibration
// file (it had recorded itself as the section's origin) with the included file's line of the section. The
// section's own file and the line of its key are what the user has to edit.
TEST_CASE("config: regression: a missing key of an included, calibrated section names the wrong file and line",
          "[config][regression]") {
  TempDir dir;
  fs::create_directories(dir.path / "cables");
  const std::string part_text = "# a part\n# more comment\ndiameter_m: 0.02\nmass_kg_m: 1.12\nwet_weight_N_m: 8.89\n"
                                "added_mass_kg_m: 0.24\nloading: {law: bare, normal_drag_coeff: 1.2, "
                                "tangential_drag_coeff: 0.01}\n";
  const std::string part = dir.write("cables/part.yaml", part_text);
  const std::string cal_text = "# fitted\ncable:\n  loading:\n    normal_drag_coeff: -0.5\n";
  const std::string main_text = R"(name: t
calibration: cal.yaml
end_body: {type: none}
tow_point: {motion: straight, speed_m_s: 1.0}
cable:
  include: cables/part.yaml
  links: 10
simulation: {duration_s: 10}
)";
  const std::string main = dir.write("main.yaml", main_text);
  SECTION("the missing key: the section's line in the including file; the calibrated value: its own file") {
    const std::string cal = dir.write("cal.yaml", cal_text);
    for (const std::vector<std::string>& sets : {std::vector<std::string>{}, {"simulation.duration_s=20"}}) {
      const auto ps = problems_of_file(main, sets);
      INFO(dump(ps));
      REQUIRE(ps.size() == 2);
      const Problem missing = at(ps, "cable.length_m");
      CHECK(missing.file == main);
      CHECK(missing.line == line_of(main_text, "cable:"));
      CHECK_THAT(missing.message, Contains("required key is missing"));
      check(ps, "cable.loading.normal_drag_coeff", cal, line_of(cal_text, "normal_drag_coeff"), "-0.5", "must be >= 0");
    }
  }
  SECTION("a value the including file sets over the part names the including file and its line") {
    dir.write("cal.yaml", "cable: {loading: {normal_drag_coeff: 0.5}}\n");
    const std::string over = edit(main_text, "  links: 10\n", "  links: 10\n  length_m: 100\n  diameter_m: -1\n");
    const std::string file = dir.write("over.yaml", over);
    for (const std::vector<std::string>& sets : {std::vector<std::string>{}, {"simulation.duration_s=20"}}) {
      const auto ps = problems_of_file(file, sets);
      INFO(dump(ps));
      REQUIRE(ps.size() == 1);
      check(ps, "cable.diameter_m", file, line_of(over, "diameter_m"), "-1", "must be > 0");
    }
  }
}
