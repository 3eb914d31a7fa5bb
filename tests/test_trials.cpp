// The sea-trials tables (study/trials.hpp): the published data read from data/, cases matched by their
// inputs, towsim's value, ratio or difference, and SIMRMS's figure as the paper gives it.
#include <catch2/catch.hpp>

#include <fstream>
#include <set>
#include <sstream>

#include "support.hpp"
#include "towsim/study/trials.hpp"

using namespace towsim::study;

namespace {

std::vector<TrialsCase> shipped_trials() {
  const std::string data = std::string(TOWSIM_SOURCE_DIR) + "/data/";
  return read_trials(data + "trials-table1-inputs.csv", data + "trials-table1-calibration.csv");
}

// A study holding trials cases 2 and 1 (in that order: matched by their inputs), with the given statuses.
StudyResults two_case_study(const std::string& status_of_case_1) {
  StudyResults r;
  r.name = "t";
  r.keys = {"towfish.control.depth_setpoint_m", "cable.length_m", "vehicle.guidance.figure8.turn_diameter_m",
            "vehicle.propulsion.governor.rpm_setpoint"};
  r.factors = {{40, 20}, {100, 50}, {250, 250}, {1837, 1895}};
  r.case_id = {0, 1};
  r.status = {"ok", status_of_case_1};
  return r;
}

}  // namespace

TEST_CASE("trials tables: published cases matched by inputs, ratios and differences, SIMRMS beside them", "[trials]") {
  const auto trials = shipped_trials();
  REQUIRE(trials.size() == 12);
  CHECK(trials[0].published.at("tension_level_trials_lb") == 597.0);
  CHECK(trials[1].published.empty());  // case 2: withheld (blind validation)
  // Made-up predictions.
  StudyResults r = two_case_study("ok");
  r.q["tension_top_level"] = {1000.0, 597.0 * 4.4482216152605 * 1.1};  // case 1 at 1.1 times the trials
  r.q["rmv_pitch_level"] = {0.0, (-0.62 + 2.0) * 3.14159265358979323846 / 180.0};  // 2 deg above the trials
  r.q["power_limited_fraction"] = {0.0, 0.25};
  r.q["rmv_roll_level"] = {0.0, -1e-9};  // rounds to zero: printed 0.000, not -0.000
  // Towfish depth: case 2 rose 1.2 m in its turns and sank 0.4 m (departure 1.2 m, 3 % of 40 m: beyond the
  // paper's 2.3 %); case 1 rose 0.1 m and sank 0.4 m (0.4 m, 2 % of 20 m).
  r.q["depth_level"] = {40.0, 20.0};
  r.q["depth_turn_min"] = {38.8, 19.9};
  r.q["depth_turn_max"] = {40.4, 20.4};
  std::ostringstream os;
  print_trials_tables(r, trials, os);
  const std::string out = os.str();
  INFO(out);
  // One row per case, as the paper's tables: the inputs, then per quantity trials, towsim, ratio or
  // difference, and SIMRMS as published. Case 1: trials 597 lb, towsim 656.7 (ratio 1.100), SIMRMS 0.873.
  CHECK_THAT(out, Catch::Contains("\n   1     20     50    250    1895 "));
  CHECK_THAT(out, Catch::Contains("     597      657   1.100    0.873"));
  // Pitch by difference: towsim - trials = 2.00; SIMRMS published as a value, 1.43 deg.
  CHECK_THAT(out, Catch::Contains("   -0.62     1.38    2.00     1.43"));
  CHECK_THAT(out, Catch::Contains("   -0.45     0.00    0.45     0.00"));
  CHECK_THAT(out, !Catch::Contains("-0.00"));
  // Each table's header names its quantities and comparisons: Table 1b's depths are ratios, its pitches
  // differences with SIMRMS's own value.
  const auto b = out.find("Table 1b\n"), c = out.find("Table 1c\n");
  REQUIRE(b != std::string::npos);
  REQUIRE(c != std::string::npos);
  const std::string t1b = out.substr(b, c - b);
  CHECK_THAT(t1b, Catch::Contains("RMV depth, level [m]") && Catch::Contains("RMV pitch, turn max [deg]") &&
                      Catch::Contains("case  depth  scope   turn rpm set     trials   towsim   ratio SIMRMS r") &&
                      Catch::Contains("trials   towsim    diff   SIMRMS"));
  // Case 2 has no published data: towsim alone (224.8 lb).
  CHECK_THAT(out, Catch::Contains("\n   2     40    100    250    1837 "));
  CHECK_THAT(out, Catch::Contains("       -      225       -        -"));
  // Under each quantity its MAE, towsim's beside SIMRMS's (59.700 and 75.819 lb), and the target's counts.
  CHECK_THAT(out, Catch::Contains("  59.700           75.819"));
  CHECK_THAT(out, Catch::Contains("     5 %   0 of 1           0 of 1"));
  // The targets: case 1's tension at 1.100 and SIMRMS's at 0.873 are both outside 5 %, and the summary says
  // so; the MAE is below SIMRMS's for the level tension and pitch (2.000 against 2.050), not for the level
  // roll (0.450 against 0.450 as printed; towsim's -1e-9 rad makes it 6e-8 deg smaller), and no quantity
  // without a towsim value counts. A published case in the study without a towsim value (here: none given)
  // is a miss, named, while SIMRMS is counted on it; the cases not in the study are not compared.
  CHECK_THAT(out, Catch::Contains("  engine rpm, level: towsim's error over 0 of 1 published cases, SIMRMS's over all 1; "
                                  "no towsim value in case 1 (ok)\n"));
  CHECK_THAT(out, Catch::Contains("Targets on the published cases (every case within the band):\n"
                                  "  engine rpm, level                within 1.5 %    towsim 0 of 1, SIMRMS 1 of 1; "
                                  "no towsim value in case 1 (ok)\n"
                                  "  RMV tow tension, level           within 5 %      towsim 0 of 1, SIMRMS 0 of 1\n"));
  CHECK_THAT(out, Catch::Contains("  RMV roll, turn extreme           within 5 deg    towsim 0 of 1, SIMRMS 1 of 1; "
                                  "no towsim value in case 1 (ok)\n"));
  CHECK_THAT(out, Catch::Contains("Mean absolute error below SIMRMS's: level 2 of 6 quantities, turn 0 of 6 (a quantity "
                                  "with published cases that have no towsim value does not count)\n"));
  CHECK_THAT(out, Catch::Contains("case 1 0.25 LIMITED"));
  CHECK_THAT(out, Catch::Contains("case 2 0.00"));
  CHECK_THAT(out, Catch::Contains("case 3 - "));
  CHECK_THAT(out, Catch::Contains("Towfish depth in the turns (largest departure from its level depth, m and %; the paper "
                                  "has SIMRMS within 2.3 % of the trials): case 1 0.4 (2.0 %); case 2 1.2 (3.0 %) BEYOND "
                                  "2.3 %; case 3 - (not in the study)"));
}

TEST_CASE("trials tables: a published case that failed is a miss of towsim's target, SIMRMS still counted on it",
          "[trials]") {
  // Before, a failed case left both counts: towsim 1 of 1 and SIMRMS 0 of 1 over the cases towsim had.
  const auto trials = shipped_trials();
  StudyResults r = two_case_study("lost_control");
  r.q["tension_top_turn_min"] = {900.0, NAN};  // case 1 lost control before its turn minimum
  r.q["tension_top_level"] = {1000.0, 597.0 * 4.4482216152605};  // case 1 level: exact
  std::ostringstream os;
  print_trials_tables(r, trials, os);
  const std::string out = os.str();
  INFO(out);
  // Case 1: trials 547 lb turn minimum, SIMRMS 0.945 of it (inside 15 %).
  CHECK_THAT(out, Catch::Contains("  RMV tow tension, turn min        within 15 %     towsim 0 of 1, SIMRMS 1 of 1; "
                                  "no towsim value in case 1 (lost_control)\n"));
  CHECK_THAT(out, Catch::Contains("  RMV tow tension, level           within 5 %      towsim 1 of 1, SIMRMS 0 of 1\n"));
  CHECK_THAT(out, Catch::Contains("  RMV tow tension, turn min: towsim's error over 0 of 1 published cases, SIMRMS's over "
                                  "all 1; no towsim value in case 1 (lost_control)\n"));
}

TEST_CASE("trials CSV: one row per quantity and case, SI values, empty cells where there is no value", "[trials]") {
  const auto trials = shipped_trials();
  StudyResults r = two_case_study("diverged");
  // Case 1 diverged before the end of its level window (no level values), except a depth made up to show
  // that a failed case's level value, where it has one, is kept (the window was flown before the failure).
  r.q["tension_top_level"] = {1000.0, NAN};
  r.q["rmv_pitch_level"] = {0.01, NAN};
  r.q["rmv_depth_level"] = {3.0, 3.25};
  r.q["rmv_depth_turn_min"] = {2.9, 3.1};
  std::ostringstream os;
  write_trials_csv(r, trials, UnitSystem::si, os);
  const std::string out = os.str();
  INFO(out);
  std::istringstream lines(out);
  std::string line;
  std::getline(lines, line);
  CHECK(line == "quantity,label,table,compare,units,case,study_case,status,trials,towsim,simrms,target");
  std::size_t rows = 0;
  while (std::getline(lines, line)) ++rows;
  CHECK(rows == 12 * 12);  // 12 quantities x 12 trials cases
  // Case 2 (study case 0): no published values; towsim's prediction in N.
  CHECK_THAT(out, Catch::Contains("tension_top_level,\"RMV tow tension, level\",1a,ratio,N,2,0,ok,,1000,,0.05\n"));
  // Case 1 (study case 1) diverged: no towsim value; trials 597 lb and SIMRMS 0.873 x 597 lb, in N.
  CHECK_THAT(out, Catch::Contains("tension_top_level,\"RMV tow tension, level\",1a,ratio,N,1,1,diverged,2655.58830431"));
  CHECK_THAT(out, Catch::Contains(",,2318.328589"));
  // Angles in rad; SIMRMS published as an angle (1.43 deg), not a ratio.
  CHECK_THAT(out, Catch::Contains("rmv_pitch_level,\"RMV pitch, level\",1b,difference,rad,1,1,diverged,-0.0108210413"));
  CHECK_THAT(out, Catch::Contains(",,0.0249582083"));
  CHECK_THAT(out, Catch::Contains("rmv_depth_level,\"RMV depth, level\",1b,ratio,m,1,1,diverged,3.1,3.25,"));
  CHECK_THAT(out, Catch::Contains("rmv_depth_turn_min,\"RMV depth, turn min\",1b,ratio,m,1,1,diverged,3.096,,"));
  // The targets: a fraction for a ratio, the row's units for a difference (5 deg in rad), none for depth.
  const auto last_cell = [](const std::string& csv, const std::string& quantity) {
    std::set<std::string> cells;  // the last cell of each of the quantity's rows
    std::istringstream in(csv);
    for (std::string row; std::getline(in, row);)
      if (row.rfind(quantity + ",", 0) == 0) cells.insert(row.substr(row.rfind(',') + 1));
    return cells;
  };
  CHECK(last_cell(out, "rmv_roll_turn_extreme") == std::set<std::string>{"0.08726646259971647"});
  CHECK(last_cell(out, "speed_turn_min") == std::set<std::string>{"0.1"});
  CHECK(last_cell(out, "rmv_depth_turn_min") == std::set<std::string>{""});
  // Case 3 is not in the study.
  CHECK_THAT(out, Catch::Contains("tension_top_level,\"RMV tow tension, level\",1a,ratio,N,3,,not_in_study,7819.97359962"));
  // The trials system: lbf and deg.
  std::ostringstream tr;
  write_trials_csv(r, trials, UnitSystem::trials, tr);
  CHECK_THAT(tr.str(), Catch::Contains("tension_top_level,\"RMV tow tension, level\",1a,ratio,lbf,1,1,diverged,597,,521.18"));
  CHECK_THAT(tr.str(), Catch::Contains("rmv_pitch_level,\"RMV pitch, level\",1b,difference,deg,1,1,diverged,-0.62,,1.43,"));
  CHECK(last_cell(tr.str(), "rmv_roll_turn_extreme") == std::set<std::string>{"5"});
}

// The trials data files are read as the waypoint files are (io/csv_file.hpp): a regular file of bounded
// size, CRLF and '#' comment lines allowed; a missing file, a directory, /dev/zero, a short row and a cell
// that is not a number are errors that name the file (and the line).
TEST_CASE("the trials data files: comments and CRLF are read, bad files are named", "[trials]") {
  const towsim::test::TempDir d("trials-csv");
  const std::string data = std::string(TOWSIM_SOURCE_DIR) + "/data/";
  const std::string inputs = (d.path / "inputs.csv").string();
  auto write = [&](const std::string& text) {
    std::ofstream(inputs, std::ios::binary) << text;
  };
  write("# the trials inputs\r\ncase,vdt_depth_m,scope_m,turn_dia_m,rpm_setpoint\r\n\r\n1,20,50,250,1895\r\n");
  const auto t = read_trials(inputs, data + "trials-table1-calibration.csv");
  REQUIRE(t.size() == 1);
  CHECK(t[0].number == 1);
  CHECK(t[0].rpm == 1895.0);
  CHECK(t[0].published.at("rpm_level_trials") == 1890.0);
  auto fails = [&](const std::string& path, const std::string& text) {
    CHECK_THROWS_WITH(read_trials(path, data + "trials-table1-calibration.csv"), Catch::Contains(text));
  };
  fails((d.path / "none.csv").string(), "none.csv: cannot open the trials data file (not found)");
  fails(d.path.string(), "not a regular file");
  fails("/dev/zero", "/dev/zero: not a regular file");
  write("case,vdt_depth_m,scope_m,turn_dia_m,rpm_setpoint\n1,20,50,250\n");
  fails(inputs, "inputs.csv:2: 4 fields, the header has 5");
  write("case,vdt_depth_m,scope_m,turn_dia_m,rpm_setpoint\n1,20,fifty,250,1895\n");
  fails(inputs, "'fifty' is not a number");
  // strtod read these as numbers: NaN and infinity ran as a case, 0x32 as 50 m.
  // A case number beyond an int was cast anyway (undefined behaviour), 1.5 truncated to 1.
  for (const std::string bad : {"1e300", "1.5", "0"}) {
    write("case,vdt_depth_m,scope_m,turn_dia_m,rpm_setpoint\n" + bad + ",20,50,250,1895\n");
    fails(inputs, "case '" + bad + "' is not a whole number from 1 to 1000000");
  }
  for (const std::string bad : {"nan", "inf", "0x32", "5 0"}) {
    write("case,vdt_depth_m,scope_m,turn_dia_m,rpm_setpoint\n1,20," + bad + ",250,1895\n");
    fails(inputs, "'" + bad + "' is not a number (a finite decimal one)");
  }
}

// A study over the trials factors at other levels (the default study) has no trials case: the tables and
// the CSV say so instead of printing a table of nothing.
TEST_CASE("trials tables of a study with none of the trials cases are an error that says why", "[trials]") {
  const auto trials = shipped_trials();
  StudyResults r = two_case_study("ok");
  r.factors[0] = {60, 100};  // towfish depths of no trials case at these scopes
  std::ostringstream os;
  CHECK_THROWS_WITH(print_trials_tables(r, trials, os),
                    Catch::Contains("study t has none of the 12 trials cases") &&
                        Catch::Contains("data/trials-table1-inputs.csv"));
  CHECK_THROWS_WITH(write_trials_csv(r, trials, UnitSystem::si, os), Catch::Contains("has none of the 12 trials cases"));
  r.factors[0] = {60, 20};  // one of them is trials case 1: a table with that case
  CHECK_NOTHROW(write_trials_csv(r, trials, UnitSystem::si, os));
}

TEST_CASE("towsim case names the sea-trials case a study case flies", "[trials][cli]") {
  // Study ids count from 0, the paper's cases from 1: case 7 of the table1 study is trials case 8.
  const towsim::test::TempDir d("trials-case");
  const std::string out = d / "t.h5";
  const std::string study = std::string(TOWSIM_SOURCE_DIR) + "/studies/table1.yaml";
  REQUIRE(towsim::test::towsim_cli("study " + study + " -q --set simulation.duration_s=2 -o " + out, 120).code == 0);
  const auto c = towsim::test::towsim_cli("case " + out + " 7", 30, false);
  REQUIRE(c.code == 0);
  CHECK(c.out.rfind("# case 7 (trials case 8) of study table1 (", 0) == 0);
}
