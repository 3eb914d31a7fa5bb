// The study commands as a user meets them (issue 10, items 4, 5 and 9): a mistake in a study fails before
// any case runs and names the study file's line; failed cases are counted and listed and give a documented
// exit code; --set and `towsim case` (whose configuration reruns the case to the bit); tables with one
// aligned line per case and the same units in the table, its CSV, the statistics and the envelope; the
// envelope refuses what it cannot draw.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "support.hpp"
#include "towsim/model/number_text.hpp"
#include "towsim/io/h5_file.hpp"
#include "towsim/study/table.hpp"

namespace fs = std::filesystem;
using towsim::io::H5File;
using towsim::test::TempDir;
using towsim::test::same_bits;

namespace {

const auto sh = [](const std::string& args, int seconds = 60) { return towsim::test::towsim_cli(args, seconds); };
const std::string kCfg = std::string(TOWSIM_CONFIG_DIR) + "/prescribed.yaml";

// Short runs of the prescribed tow point over depth x speed x towfish mass; a depth of 150 m is deeper than
// the 120 m scope, so cases 4 to 7 are infeasible (a cross-check: the study runs them and records why).
std::string grid_study(const std::string& extra = "") {
  return "name: g\nbase: " + kCfg +
         "\nset: {simulation.duration_s: 6, tow_point.turn.start_s: 2, cable.length_m: 120}\n"
         "design: grid\nfactors:\n"
         "  - {key: towfish.control.depth_setpoint_m, values: [60, 150]}\n"
         "  - {key: tow_point.speed_kn, values: [8, 10]}\n"
         "  - {key: towfish.mass_kg, values: [500, 560]}\n"
         "output: {rate_hz: 2}\n" +
         extra;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

// Whitespace-separated tokens of a line with their [begin, end) columns.
std::vector<std::pair<std::size_t, std::size_t>> spans(const std::string& line) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && line[i] == ' ') ++i;
    if (i == line.size()) break;
    const std::size_t b = i;
    while (i < line.size() && line[i] != ' ') ++i;
    out.emplace_back(b, i);
  }
  return out;
}

std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
  return out;
}

}  // namespace

TEST_CASE("a misspelt factor key or a bad level stops a study before any case runs, naming the study file's line",
          "[study][cli]") {
  TempDir d("loud");
  struct Bad {
    std::string body, message;
  };
  const std::string head = "name: b\nbase: " + kCfg + "\nset: {simulation.duration_s: 4}\ndesign: grid\nfactors:\n";
  const std::vector<Bad> bad = {
      {head + "  - {key: tow_point.speed_kn, values: [8, 10]}\n  - {key: cable.lenght_m, values: [150, 250]}\n",
       "b.yaml:7: key 'cable.lenght_m' = '150': factor 'cable.lenght_m' at 150: unknown key"},
      {head + "  - {key: cable.diameter_m, values: [0.01, -1]}\n",
       "b.yaml:6: key 'cable.diameter_m' = '-1': factor 'cable.diameter_m' at -1: must be > 0"},
      {"name: b\nbase: " + kCfg + "\nset: {simulation.duraton_s: 4}\ndesign: list\nfactors:\n"
                                  "  - {key: tow_point.speed_kn, values: [8, 10]}\n",
       "b.yaml:3: key 'simulation.duraton_s'"},
      // A factor of a section the base does not have (a tow vehicle's rpm behind the prescribed tow point)
      // was "--set: ... required key is missing", 44 times, with no line.
      {head + "  - {key: vehicle.propulsion.governor.rpm_setpoint, values: [2000, 2400]}\n",
       "b.yaml:6: key 'vehicle.propulsion.governor.rpm_setpoint' = '2000': factor "
       "'vehicle.propulsion.governor.rpm_setpoint' at 2000: this configuration has no 'vehicle'"},
  };
  for (const Bad& b : bad) {
    const auto r = sh("study " + d.file("b.yaml", b.body) + " -q -o " + (d / "b.h5"));
    INFO(r.out);
    CHECK(r.code == 2);
    CHECK_THAT(r.out, Catch::Contains(b.message));
    CHECK_FALSE(fs::exists(d / "b.h5"));
    CHECK_FALSE(fs::exists(d / "b.h5.d"));  // no case ran
  }
  // A typo in `set` no longer hides a bad factor level, and `samples` on a grid is one problem, not also an
  // unknown key.
  const auto both = sh("study " + d.file("b.yaml", "name: b\nbase: " + kCfg + "\nset: {simulation.duraton_s: 4}\n"
                                                   "design: grid\nfactors:\n  - {key: cable.diameter_m, values: [0.01, -1]}\n") +
                       " -q -o " + (d / "b.h5"));
  CHECK(both.code == 2);
  CHECK_THAT(both.out, Catch::Contains("2 configuration errors") && Catch::Contains("b.yaml:3: key 'simulation.duraton_s'") &&
                           Catch::Contains("b.yaml:6: key 'cable.diameter_m' = '-1'"));
  const auto grid_samples =
      sh("check " + d.file("g.yaml", "name: b\nbase: " + kCfg + "\nsamples: 10\ndesign: grid\nfactors:\n"
                                     "  - {key: cable.diameter_m, values: [0.01]}\n"));
  CHECK(grid_samples.code == 2);
  CHECK_THAT(grid_samples.out, Catch::Contains("1 configuration error:\n") && Catch::Contains("only sampled designs take samples"));
  // The misspelt key is reported once, not once per level.
  const auto r = sh("study " + d.file("b.yaml", bad[0].body) + " -q -o " + (d / "b.h5"));
  CHECK(r.out.find("unknown key") == r.out.rfind("unknown key"));
}

TEST_CASE("failed cases are counted by status and listed, exit 9 when one failed as --fail-on says, then --set, shards and towsim case",
          "[study][cli]") {
  TempDir d("fails");
  const std::string study = d.file("g.yaml", grid_study());
  const std::string out = d / "g.h5";
  const auto r = sh("study " + study + " -q -j 2 --fail-on error,infeasible -o " + out);
  INFO(r.out);
  CHECK(r.code == 9);
  CHECK_THAT(r.out, Catch::Contains("4 of 8 cases failed: 4 infeasible"));
  for (const char* id : {"infeasible: case 4: ", "infeasible: case 5: ", "infeasible: case 6: ", "... and 1 more"})
    CHECK_THAT(r.out, Catch::Contains(id));
  CHECK_THAT(r.out, Catch::Contains("deeper than the tow point depth plus the cable scope"));
  // The reason names the study file's line of the factor whose level it is, not "--set".
  CHECK_THAT(r.out, Catch::Contains(study + ":6: key 'towfish.control.depth_setpoint_m' = '150': deeper than"));
  CHECK(fs::exists(out));  // what was computed is kept
  // The failures are reported again on resume (from the case files), and the exit code is configurable.
  const auto none = sh("study " + study + " -q --resume --fail-on none -o " + out);
  CHECK(none.code == 0);
  CHECK_THAT(none.out, Catch::Contains("8 already done"));
  CHECK_THAT(none.out, Catch::Contains("4 of 8 cases failed: 4 infeasible"));
  CHECK(sh("study " + study + " -q --resume -o " + out).code == 0);  // infeasible is an outcome, not an error
  CHECK(sh("study " + study + " -q --resume --fail-on diverged,lost_control -o " + out).code == 0);
  CHECK(sh("study " + study + " -q --resume --fail-on error,infeasible -o " + out).code == 9);
  CHECK(sh("study " + study + " -q --resume --fail-on bogus -o " + out).code == 2);

  // --set applies to every case and is recorded; a factor key cannot be set.
  const auto set = sh("study " + study + " -q --fail-on none --set simulation.duration_s=3 -o " + (d / "s.h5"));
  REQUIRE(set.code == 0);
  const H5File f = H5File::open_read(d / "s.h5");
  CHECK(f.read_doubles("/histories/time").size() == 7);  // 3 s at 2 Hz; the study's own 6 s gives 13
  CHECK(H5File::open_read(out).read_doubles("/histories/time").size() == 13);
  CHECK(f.attr_strings("/", "command_line_set") == std::vector<std::string>{"simulation.duration_s=3"});
  // A bad --set of a key that the study's `set` also holds is the command line's, not the study file's.
  const auto bad_set = sh("study " + study + " --list --set simulation.duration_s=abc");
  CHECK(bad_set.code == 2);
  CHECK_THAT(bad_set.out, Catch::Contains("--set: key 'simulation.duration_s' = 'abc': must be a number"));
  const auto factor = sh("study " + study + " -q --set tow_point.speed_kn=9 -o " + (d / "x.h5"));
  CHECK(factor.code == 2);
  CHECK_THAT(factor.out, Catch::Contains("--set: key 'tow_point.speed_kn' = '9': is a factor of the study"));
  // Shards with the same --set merge into the same file (a fake job array: --shard K/N, then merge).
  for (const char* k : {"1/2", "2/2"})
    CHECK(sh("study " + study + " -q --fail-on none --set simulation.duration_s=3 --shard " + k + " -o " +
             (d / ("part" + std::string(1, k[0]) + ".h5")))
              .code == 0);
  REQUIRE(sh("merge " + (d / "m.h5") + " " + (d / "part1.h5") + " " + (d / "part2.h5")).code == 0);
  CHECK(same_bits(H5File::open_read(d / "m.h5").read_doubles("/histories/tension_top"),
                  f.read_doubles("/histories/tension_top")));
  // A shard given twice, and a shard killed before its file was written (its case folder only), are named.
  const auto twice = sh("merge " + (d / "m2.h5") + " " + (d / "part1.h5") + " " + (d / "part1.h5"));
  CHECK(twice.code == 1);
  CHECK_THAT(twice.out, Catch::Contains("part1.h5 is given more than once"));
  // A shard left off the command line: its cases are not to be run again, its file is to be given.
  const auto one = sh("merge " + (d / "m4.h5") + " " + (d / "part1.h5"));
  CHECK(one.code == 1);
  CHECK_THAT(one.out, Catch::Contains("cases belong to none of the 1 shard files given (") &&
                         Catch::Contains("): give every shard's file to merge"));
  CHECK_THAT(one.out, !Catch::Contains("--resume"));
  fs::rename(d / "part2.h5", d / "killed.h5");
  fs::rename(d / "part2.h5.d", d / "part3.h5.d");
  const auto killed = sh("merge " + (d / "m3.h5") + " " + (d / "part1.h5") + " " + (d / "part3.h5"));
  CHECK(killed.code == 1);
  CHECK_THAT(killed.out, Catch::Contains("shard " + (d / "part3.h5") + " did not finish") &&
                             Catch::Contains("with --resume"));

  // towsim case: the resolved configuration of case 3, which towsim run reproduces to the bit.
  const auto cas = towsim::test::towsim_cli("case " + (d / "s.h5") + " 3", 30, false);
  REQUIRE(cas.code == 0);
  CHECK_THAT(cas.out, Catch::Contains("# case 3 of study g"));
  CHECK_THAT(cas.out, Catch::Contains("tow_point.speed_kn=10"));
  const std::string yaml = d.file("case3.yaml", cas.out);
  REQUIRE(sh("run " + yaml + " -o " + (d / "r3.h5")).code == 0);
  const H5File run = H5File::open_read(d / "r3.h5");
  std::vector<std::size_t> dims;
  const auto hist = f.read_doubles("/histories/tension_top", &dims);
  const auto row = std::vector<double>(hist.begin() + 3 * static_cast<long>(dims[1]), hist.begin() + 4 * static_cast<long>(dims[1]));
  CHECK(run.read_doubles("/history/tension_top") == row);
  CHECK(run.read_doubles("/history/time") == f.read_doubles("/histories/time"));
  // An edit of the study file since (a comment) changes nothing: the case comes from the study's recorded text.
  {
    std::ofstream more(study, std::ios::app);
    more << "# a note added after the study ran\n";
  }
  const auto again = towsim::test::towsim_cli("case " + (d / "s.h5") + " 3", 30, false);
  CHECK(again.code == 0);
  CHECK(again.out == cas.out);
  const auto missing = sh("case " + (d / "s.h5") + " 99");
  CHECK(missing.code == 2);
  CHECK_THAT(missing.out, Catch::Contains("case 99 is not in"));
}

TEST_CASE("towsim table: one aligned line per case, units on every column, the same units in CSV, stats and envelope",
          "[study][cli][table]") {
  TempDir d("table");
  const std::string out = d / "g.h5";
  REQUIRE(sh("study " + d.file("g.yaml", grid_study()) + " -q --fail-on none -o " + out).code == 0);

  // The table: title, factor legend, header, units, then exactly one line per case, aligned.
  const auto t = towsim::test::towsim_cli("table " + out + " --units trials", 30, false);
  REQUIRE(t.code == 0);
  const auto lines = lines_of(t.out);
  REQUIRE(lines.size() == 4 + 8);
  CHECK_THAT(lines[1], Catch::Contains("depth_setpoint_m = towfish.control.depth_setpoint_m"));
  const auto head = spans(lines[2]), units = spans(lines[3]);
  REQUIRE(lines[2].rfind("case", 0) == 0);
  CHECK(units.size() == head.size() - 2);  // every column but the case id and the status has units
  for (const auto& [b, e] : units) {
    CHECK(lines[3][b] == '[');
    CHECK(lines[3][e - 1] == ']');
    bool under = false;
    for (const auto& h : head) under = under || h.second == e;
    CHECK(under);
  }
  for (std::size_t i = 0; i < 8; ++i) {
    const auto cells = spans(lines[4 + i]);
    INFO(lines[4 + i]);
    REQUIRE(cells.size() == head.size());
    for (std::size_t k = 0; k < cells.size(); ++k) CHECK((cells[k].second == head[k].second || cells[k].first == head[k].first));
    CHECK(lines[4 + i].substr(cells[0].first, cells[0].second - cells[0].first) == std::to_string(i));
  }
  for (const char* u : {"[lbf]", "[kn]", "[deg]", "[m]"}) CHECK_THAT(lines[3], Catch::Contains(u));
  CHECK_THAT(lines[3], !Catch::Contains("[N]"));
  // The speed factor's units read as its key and the docs write them (the file keeps CF's "knot").
  const auto si = towsim::test::towsim_cli("table " + out, 30, false);
  REQUIRE(si.code == 0);
  CHECK_THAT(lines_of(si.out)[3], Catch::Contains("[kn]") && !Catch::Contains("[knot]"));

  // --quantities picks the columns (the same in the CSV); an unknown one is named with the ones there are.
  const auto two = towsim::test::towsim_cli("table " + out + " --quantities depth_level,speed_level", 30, false);
  REQUIRE(two.code == 0);
  CHECK(spans(lines_of(two.out)[2]).size() == 5 + 2);
  const auto spaced = towsim::test::towsim_cli("table " + out + " --quantities 'depth_level, speed_level'", 30, false);
  CHECK(spaced.code == 0);
  CHECK(spaced.out == two.out);
  CHECK(csv_fields(lines_of(sh("table " + out + " --quantities depth_level --csv").out)[0]).size() == 5 + 1 + 1);
  const auto bogus = sh("table " + out + " --quantities depth_levle");
  CHECK(bogus.code == 2);  // a command-line value the file does not hold: invalid input
  CHECK_THAT(bogus.out, Catch::Contains("no quantity 'depth_levle'"));
  CHECK_THAT(bogus.out, Catch::Contains("depth_level"));

  // The CSV: the same columns (and a reason), in the same units, at full precision.
  const auto c = towsim::test::towsim_cli("table " + out + " --units trials --csv", 30, false);
  REQUIRE(c.code == 0);
  const auto rows = lines_of(c.out);
  const auto names = csv_fields(rows[0]);
  REQUIRE(names.size() == head.size() + 1);
  CHECK(names.back() == "reason");
  for (std::size_t k = 5; k < head.size(); ++k) {
    std::string label = lines[2].substr(head[k].first, head[k].second - head[k].first);
    if (label.rfind("T_", 0) == 0) label = "tension_" + label.substr(2);
    CHECK(names[k].rfind(label, 0) == 0);
  }
  CHECK(names[5] == "tension_top_level_lbf");
  const H5File f = H5File::open_read(out);
  const auto T = f.read_doubles("/results/tension_top_level");
  std::vector<double> ok_lbf;
  for (std::size_t i = 0; i < 8; ++i) {
    const auto v = csv_fields(rows[1 + i]);
    if (i < 4) {
      CHECK(std::stod(v[5]) == Approx(T[i] / 4.4482216152605).epsilon(1e-15));
      ok_lbf.push_back(std::stod(v[5]));
    } else {
      CHECK(v[4] == "infeasible");
    }
  }
  const auto kn = csv_fields(rows[1])[11];
  CHECK(std::stod(kn) == Approx(f.read_doubles("/results/speed_level")[0] * 3600 / 1852).epsilon(1e-15));

  // --stats in the same units: mean and standard deviation of the successful cases, P(T > V) with its interval.
  double mean = 0, ss = 0;
  for (double v : ok_lbf) mean += v / 4;
  for (double v : ok_lbf) ss += (v - mean) * (v - mean);
  const double sd = std::sqrt(ss / 3);
  char ex[64];
  std::snprintf(ex, sizeof ex, "tension_top_level=%.6f", mean);
  const double threshold = std::stod(std::string(ex).substr(18));
  const auto s = towsim::test::towsim_cli("table " + out + " --units trials --stats --exceed " + ex, 30, false);
  REQUIRE(s.code == 0);
  bool found = false;
  for (const auto& l : lines_of(s.out)) {
    if (l.rfind("tension_top_level ", 0) != 0) continue;
    found = true;
    std::stringstream ls(l);
    std::string name, unit;
    double n = 0, m = 0, sdev = 0;
    ls >> name >> unit >> n >> m >> sdev;
    CHECK(unit == "lbf");
    CHECK(n == 4);
    CHECK(m == Approx(mean).margin(0.05));
    CHECK(sdev == Approx(sd).margin(0.05));
  }
  CHECK(found);
  const std::size_t above = static_cast<std::size_t>(std::count_if(ok_lbf.begin(), ok_lbf.end(), [&](double v) { return v > threshold; }));
  const auto [lo, hi] = towsim::study::wilson_interval(above, 4);
  char expect[200];
  std::snprintf(expect, sizeof expect, "lbf) = %.4f (%zu of 4 cases; 95 %% interval [%.4f, %.4f])", above / 4.0, above, lo, hi);
  CHECK_THAT(s.out, Catch::Contains(expect));
  // The 4 infeasible cases have no value: over all 8 the probability lies between above / 8 and (above + 4) / 8.
  std::snprintf(expect, sizeof expect, "; 4 of 8 cases failed and are not counted: over all 8, between %.4f (none of "
                "them above) and %.4f (all)\n", above / 8.0, (above + 4) / 8.0);
  CHECK_THAT(s.out, Catch::Contains(expect));
  // Counts print as integers (n: 4 cases), the smallest step in significant digits, and no -0.00; a
  // threshold on a quantity no case has (no tow vehicle: no rpm) is refused before anything prints.
  CHECK_THAT(s.out, Catch::Matches("[\\s\\S]*\nsteps_rejected +1 +4 +[0-9.]+ [\\s\\S]*"));
  CHECK_THAT(s.out, !Catch::Contains(" -0.00 ") && !Catch::Contains("\nstep_min                 s        4     0.00 "));
  // The same statistics as CSV, full precision: the row of the thresholded quantity carries P and its interval.
  const auto sc = towsim::test::towsim_cli("table " + out + " --units trials --stats --csv --exceed " + ex, 30, false);
  REQUIRE(sc.code == 0);
  const auto crows = lines_of(sc.out);
  CHECK(crows[0] == "quantity,units,n,mean,sd,p5,p50,p95,min,max,threshold,p_exceed,above,p_exceed_low95,p_exceed_high95,"
                    "failed,p_exceed_all_min,p_exceed_all_max");
  bool thresholded = false, plain = false;
  for (const auto& l : crows) {
    const auto v = csv_fields(l);
    if (v[0] == "tension_top_level") {
      thresholded = true;
      CHECK(v[1] == "lbf");
      CHECK(std::stod(v[3]) == Approx(mean).epsilon(1e-12));
      CHECK(std::stod(v[4]) == Approx(sd).epsilon(1e-9));
      CHECK(std::stod(v[10]) == Approx(threshold));
      CHECK(std::stoul(v[12]) == above);
      CHECK(std::stod(v[11]) == Approx(above / 4.0));
      CHECK(std::stod(v[13]) == Approx(lo).epsilon(1e-12));
      CHECK(std::stod(v[14]) == Approx(hi).epsilon(1e-12));
      CHECK(v[15] == "4");
      CHECK(std::stod(v[16]) == Approx(above / 8.0).epsilon(1e-15));
      CHECK(std::stod(v[17]) == Approx((above + 4) / 8.0).epsilon(1e-15));
    }
    if (v[0] == "depth_level") {
      plain = true;
      CHECK(v.size() == 17);  // (csv_fields drops the last, empty cell)
      CHECK(v[15] == "4");
      CHECK(l.size() > 8);
      CHECK(l.substr(l.size() - 9) == ",,,,,,4,,");
    }
  }
  CHECK(thresholded);
  CHECK(plain);
  CHECK(towsim::test::towsim_cli("table " + out + " --stats --exceed rpm_level=100", 30, false).out.empty());
  const auto no_rpm = sh("table " + out + " --stats --exceed rpm_level=100");
  CHECK(no_rpm.code == 2);
  CHECK_THAT(no_rpm.out, Catch::Contains("--exceed rpm_level: no successful case has a value of it"));
  // A study in which no case ended ok: every P is unknown, anywhere in [0, 1] over all cases, and says so (it
  // was exit 2 with "a quantity of a part this study's model lacks").
  const std::string none_ok = d / "none.h5";
  const std::string none_def = "name: none\nbase: " + kCfg +
                               "\nset: {simulation.duration_s: 6}\ndesign: list\nfactors:\n"
                               "  - {key: towfish.control.depth_setpoint_m, values: [1e5, 2e5]}\n";
  REQUIRE(sh("study " + d.file("none.yaml", none_def) + " -q --fail-on none -o " + none_ok).code == 0);
  const auto unknown = sh("table " + none_ok + " --stats --exceed tension_top_level=100");
  INFO(unknown.out);
  CHECK(unknown.code == 0);
  CHECK_THAT(unknown.out, Catch::Contains("no case ended ok: nothing to take statistics of"));
  CHECK_THAT(unknown.out, Catch::Contains("P(tension_top_level > 100 N) unknown: none of the 2 cases ended ok, so over "
                                          "all it is between 0 and 1"));
  const auto unknown_csv = towsim::test::towsim_cli("table " + none_ok + " --stats --csv --exceed tension_top_level=100", 30, false);
  CHECK(unknown_csv.code == 0);
  CHECK_THAT(unknown_csv.out, Catch::Contains("\ntension_top_level,N,0,,,,,,,,100,,0,,,2,0,1\n"));

  // The envelope in the same units; a third factor that varies within the cells needs --reduce.
  const std::string x = " --x towfish.control.depth_setpoint_m --y tow_point.speed_kn --z tension_top_level";
  const auto three = sh("envelope " + out + x);
  CHECK(three.code == 1);
  CHECK_THAT(three.out, Catch::Contains("also varies towfish.mass_kg"));
  CHECK_THAT(three.out, Catch::Contains("--reduce max"));
  const auto e = towsim::test::towsim_cli("envelope " + out + x + " --reduce max --units trials", 30, false);
  REQUIRE(e.code == 0);
  const auto erows = lines_of(e.out);
  CHECK(erows[0] == "towfish.control.depth_setpoint_m,tow_point.speed_kn,max_tension_top_level_lbf,state,"
                    "power_limited_fraction,cases,failed");
  CHECK(std::stod(csv_fields(erows[1])[2]) == Approx(std::max(ok_lbf[0], ok_lbf[1])).epsilon(1e-15));
  CHECK(csv_fields(erows[1])[5] == "2");  // two masses per cell
  CHECK(csv_fields(erows[1])[6] == "0");
  CHECK(csv_fields(erows[2])[3] == "infeasible");  // depth 150 m at 8 kn
  CHECK(csv_fields(erows[2])[6] == "2");
  // --png without -o: the PNG only (no CSV on standard output, no CSV left beside it).
  const auto png = sh("envelope " + out + x + " --reduce max --png " + (d / "map.png"));
  REQUIRE(png.code == 0);
  CHECK_THAT(png.out, !Catch::Contains("state"));
  CHECK(fs::file_size(d / "map.png") > 1000);
  for (const auto& entry : fs::directory_iterator(d.path)) CHECK(entry.path().extension() != ".csv");
  const auto same = sh("envelope " + out + " --x tow_point.speed_kn --y tow_point.speed_kn --z depth_level");
  CHECK(same.code == 2);  // invalid input (docs/exit-codes.md)
  CHECK_THAT(same.out, Catch::Contains("a map needs two different factors"));
}

TEST_CASE("Wilson score intervals match the published values", "[study][table]") {
  // Newcombe, "Two-sided confidence intervals for the single proportion", Stat. Med. 17 (1998), Table I.
  const auto [a0, b0] = towsim::study::wilson_interval(0, 10);
  CHECK(a0 == 0.0);
  CHECK(b0 == Approx(0.2775).margin(5e-5));
  const auto [a5, b5] = towsim::study::wilson_interval(5, 10);
  CHECK(a5 == Approx(0.2366).margin(5e-5));
  CHECK(b5 == Approx(0.7634).margin(5e-5));
  const auto [a10, b10] = towsim::study::wilson_interval(10, 10);
  CHECK(a10 == Approx(0.7225).margin(5e-5));
  CHECK(b10 == Approx(1.0).margin(1e-12));
}

TEST_CASE("table and envelope say what a run file or a Monte Carlo file is instead of failing on it",
          "[study][cli]") {
  TempDir d("kinds");
  REQUIRE(sh("run " + kCfg + " --set simulation.duration_s=1 -o " + (d / "run.h5")).code == 0);
  const auto t = sh("table " + (d / "run.h5"));
  CHECK(t.code == 1);
  CHECK_THAT(t.out, Catch::Contains("is a run file (towsim run), not a study file"));
  CHECK_THAT(t.out, !Catch::Contains("attribute 'study' not found"));
  const std::string mc = d.file("mc.yaml", "name: mc\nbase: " + kCfg +
                                                "\nset: {simulation.duration_s: 2}\n"
                                                "design: monte_carlo\nsamples: 3\nfactors:\n"
                                                "  - {key: tow_point.speed_kn, distribution: {type: uniform, low: 8, high: 10}}\n"
                                                "  - {key: towfish.mass_kg, distribution: {type: normal, mean: 530, sd: 5}}\n");
  REQUIRE(sh("study " + mc + " -q -o " + (d / "mc.h5")).code == 0);
  const auto e = sh("envelope " + (d / "mc.h5") + " --x tow_point.speed_kn --y towfish.mass_kg --z depth_level");
  CHECK(e.code == 1);
  CHECK_THAT(e.out, Catch::Contains("is a monte_carlo design"));
  CHECK_THAT(e.out, Catch::Contains("--stats"));
}

TEST_CASE("towsim sobol flags an index whose interval is wider than --max-width and says how many samples",
          "[study][cli][sobol]") {
  TempDir d("sobol");
  const std::string study = d.file("s.yaml", "name: s\nbase: " + kCfg +
                                                 "\nset: {simulation.duration_s: 2}\n"
                                                 "design: saltelli\nsamples: 8\nfactors:\n"
                                                 "  - {key: tow_point.speed_kn, distribution: {type: uniform, low: 8, high: 10}}\n"
                                                 "  - {key: towfish.mass_kg, distribution: {type: uniform, low: 500, high: 560}}\n");
  REQUIRE(sh("study " + study + " -q -o " + (d / "s.h5")).code == 0);
  const auto wide = sh("sobol " + (d / "s.h5") + " --z tension_top_level --bootstrap 200");
  INFO(wide.out);
  REQUIRE(wide.code == 0);
  CHECK_THAT(wide.out, Catch::Contains("  WIDE"));
  CHECK_THAT(wide.out, Catch::Contains("raise the study's samples from 8 to about"));
  // With a tolerance no 8-sample interval can break, nothing is flagged.
  const auto loose = sh("sobol " + (d / "s.h5") + " --z tension_top_level --bootstrap 200 --max-width 100");
  CHECK_THAT(loose.out, !Catch::Contains("WIDE"));

  // Without resamples there are no intervals to print (they were NaN): the indices alone.
  const auto none = sh("sobol " + (d / "s.h5") + " --z tension_top_level --bootstrap 0");
  INFO(none.out);
  CHECK(none.code == 0);
  CHECK_THAT(none.out, Catch::Contains("(no bootstrap: no intervals)"));
  CHECK_THAT(none.out, Catch::Contains("towfish.mass_kg"));
  CHECK_THAT(none.out, !Catch::Contains("nan"));
}

// A study case's configuration is a copy of its base with the case's values set; yaml-cpp's copy keeps no
// line numbers, so a problem in it named line 1 of the base ("catenary.yaml:1: key 'end_body.fixed...'",
// where the key is on line 7). The source keeps every key's line from the parse for its copies.
TEST_CASE("a study case's configuration error names the line of the key in its base file", "[study][cli][check]") {
  TempDir d("check-lines");
  const std::string base = std::string(TOWSIM_CONFIG_DIR) + "/oracles/catenary.yaml";
  std::ifstream in(base);
  std::string text;
  int line = 0, key_line = 0;
  while (std::getline(in, text) && !key_line) {
    ++line;
    if (text.find("position_m") != std::string::npos) key_line = line;
  }
  REQUIRE(key_line > 1);
  const std::string study = "name: l\nbase: " + base + "\ndesign: grid\nfactors:\n  - {key: cable.length_m, values: [200, 150]}\n";
  const auto r = sh("check " + d.file("l.yaml", study));
  INFO(r.out);
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("catenary.yaml:" + std::to_string(key_line) + ": key 'end_body.fixed.position_m'"));
}

// `towsim check` on a study or a calibration used to read it as a run configuration and list 22 missing
// keys; the study command itself checks each factor's levels with the other factors at the base, so a bad
// combination of levels surfaced only as a failed case after the run.
TEST_CASE("towsim check validates a study case by case, and a calibration at its parameters' bounds",
          "[study][cli][check]") {
  TempDir d("check-study");
  const auto ok = sh("check " + d.file("g.yaml", grid_study()));
  INFO(ok.out);
  CHECK(ok.code == 0);
  CHECK_THAT(ok.out, Catch::Contains("ok (study g, design grid: 4 of 8 cases valid, 4 infeasible; estimate 8 cases"));
  CHECK_THAT(ok.out, Catch::Contains("case 4: ") && Catch::Contains("no cable shape can reach it"));
  CHECK_THAT(ok.out, Catch::Contains("g.yaml:6: key 'towfish.control.depth_setpoint_m' = '150'"));

  // Each level is valid alone; one combination puts the anchor beyond the cable's reach.
  const std::string combo = "name: m\nbase: " + std::string(TOWSIM_CONFIG_DIR) + "/oracles/catenary.yaml\n" +
                            "design: grid\nfactors:\n  - {key: cable.length_m, values: [200, 150]}\n" +
                            "  - {key: end_body.fixed.position_m.0, values: [100, 160]}\n";
  const auto bad = sh("check " + d.file("m.yaml", combo));
  INFO(bad.out);
  CHECK(bad.code == 2);
  CHECK_THAT(bad.out, Catch::Contains("1 of 4 cases have configuration errors") &&
                          Catch::Contains("case 3: ") && Catch::Contains("farther from the tow point than the cable scope"));

  const std::string data = std::string(TOWSIM_SOURCE_DIR) + "/data/";
  const std::string cal = "name: c\nstudy: " + std::string(TOWSIM_SOURCE_DIR) + "/studies/table1.yaml\n" +
                          "trials: {inputs: " + data + "trials-table1-inputs.csv, measurements: " + data +
                          "trials-table1-calibration.csv}\ntargets:\n  - {quantity: tension_top_level, sigma: 0.03}\n";
  const auto cal_ok = sh("check " + d.file("c.yaml", cal + "parameters:\n"
                                                           "  - {key: cable.loading.normal_drag_coeff, initial: 0.5, lower: 0.2, upper: 1}\n"), 120);
  INFO(cal_ok.out);
  CHECK(cal_ok.code == 0);
  CHECK_THAT(cal_ok.out, Catch::Contains("ok (calibration c: 1 parameters, valid at their initial values and bounds"));
  const auto cal_bad = sh("check " + d.file("c.yaml", cal + "parameters:\n"
                                                            "  - {key: cable.diameter_m, initial: 0.02, lower: -0.01, upper: 0.03}\n"), 120);
  INFO(cal_bad.out);
  CHECK(cal_bad.code == 2);
  CHECK_THAT(cal_bad.out, Catch::Contains("parameter cable.diameter_m at its bound -0.01 gives an invalid configuration"));
}

TEST_CASE("a study that moves a calibrated value out of reach is warned, naming the key, its line and the calibration",
          "[study][cli][check]") {
  // prescribed.yaml takes C_n = 0.638 from configs/calibration/trials-1998.yaml.
  TempDir d("calibrated-keys");
  const std::string head = "name: k\nbase: " + kCfg + "\nset: {simulation.duration_s: 5}\ndesign: monte_carlo\nsamples: 2\nfactors:\n";
  const auto away = sh("check " + d.file("a.yaml", head + "  - {key: cable.loading.normal_drag_coeff, "
                                                         "distribution: {type: normal, mean: 0.2, sd: 0.03}}\n"));
  INFO(away.out);
  CHECK(away.code == 0);
  CHECK_THAT(away.out, Catch::Contains("a.yaml:7: warning: factor cable.loading.normal_drag_coeff, the central 95 % of its "
                                       "distribution 0.1412 to 0.2588, leaves its calibrated value 0.638415 (") &&
                           Catch::Contains("trials-1998.yaml) out of reach"));
  // Around the calibrated value, an estimate the calibration does not set, or a --set given on purpose: no word.
  const auto around = sh("check " + d.file("b.yaml", head + "  - {key: cable.loading.normal_drag_coeff, "
                                                           "distribution: {type: normal, mean: 0.638, sd: 0.024}}\n"));
  CHECK_THAT(around.out, !Catch::Contains("warning: factor"));
  const auto estimate = sh("check " + d.file("c.yaml", head + "  - {key: towfish.mass_kg, values: [500, 520]}\n"));
  CHECK_THAT(estimate.out, !Catch::Contains("warning: factor"));
  const auto cli = sh("check " + d.file("b.yaml", head + "  - {key: towfish.mass_kg, values: [500, 520]}\n") +
                      " --set cable.loading.normal_drag_coeff=0.3");
  CHECK_THAT(cli.out, !Catch::Contains("leaves its calibrated value"));
  // A study's own set that replaces it.
  const auto set = sh("check " + d.file("e.yaml", "name: k\nbase: " + kCfg + "\nset: {simulation.duration_s: 5, "
                                                  "cable.loading.normal_drag_coeff: 0.3}\ndesign: list\nfactors:\n"
                                                  "  - {key: towfish.mass_kg, values: [500, 520]}\n"));
  CHECK_THAT(set.out, Catch::Contains("e.yaml:3: warning: set cable.loading.normal_drag_coeff=0.3 leaves its calibrated value 0.638415"));
  // The shipped studies keep the calibration.
  for (const char* s : {"monte-carlo", "sobol", "table1", "default", "envelope", "table1-uncertainty"}) {
    const auto shipped = sh("check " + std::string(TOWSIM_SOURCE_DIR) + "/studies/" + s + ".yaml", 120);
    INFO(s);
    CHECK_THAT(shipped.out, !Catch::Contains("leaves its calibrated value"));
  }
}

TEST_CASE("an output naming the command's own input is refused and the input kept", "[cli][hostile]") {
  // Before, towsim run CONFIG -o CONFIG replaced the YAML with HDF5 (and a study its study file).
  TempDir d("own-input");
  const std::string cfg = d.file("c.yaml", "include: " + kCfg + "\nsimulation: {duration_s: 1}\n");
  const auto run = sh("run " + cfg + " -o " + cfg);
  CHECK(run.code == 2);
  CHECK_THAT(run.out, Catch::Contains("-o: " + cfg + " is this command's input"));
  const auto study_text = "name: s\nbase: " + cfg + "\ndesign: list\nfactors:\n  - {key: towfish.mass_kg, values: [520]}\n";
  const std::string study = d.file("s.yaml", study_text);
  const auto st = sh("study " + study + " -q -o " + study);
  CHECK(st.code == 2);
  const auto base = sh("study " + study + " -q -o " + cfg);
  CHECK(base.code == 2);
  std::ifstream in(cfg);
  const std::string kept((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(kept.rfind("include: ", 0) == 0);
}

TEST_CASE("towsim run does not replace a study's file, nor a study a run's", "[cli][study]") {
  // configs/default.yaml ran to results/default.h5 by default, where studies/default.yaml writes its
  // study: the run replaced the study file without a word and left its case folder orphaned, and the study
  // replaced the run's file. The run's default is now results/STEM-run.h5.
  TempDir d("run-over-study");
  const std::string out = d / "s.h5";
  REQUIRE(sh("study " + d.file("s.yaml", grid_study()) + " -q --fail-on none -o " + out).code == 0);
  const std::string short_run = " --set simulation.duration_s=2 --set tow_point.turn.start_s=1";
  const auto r = sh("run " + kCfg + short_run + " -o " + out);
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Catch::Contains("'" + out + "' belongs to the study 'g' (towsim study): a run would replace it"));
  CHECK(H5File::open_read(out).has_attr("/", "study"));
  // A case folder alone (the study file not yet written) is a study's too.
  fs::create_directories(d / "t.h5.d");
  CHECK(sh("run " + kCfg + short_run + " -o " + (d / "t.h5")).code == 2);
  // A run's own earlier file is replaced as before.
  const std::string run_out = d / "r.h5";
  REQUIRE(sh("run " + kCfg + short_run + " -o " + run_out).code == 0);
  CHECK(sh("run " + kCfg + short_run + " -o " + run_out).code == 0);
  // A study does not replace a run's file: refused before any case runs, the run's file kept.
  const auto over = sh("study " + d.file("s2.yaml", grid_study()) + " -q --fail-on none -o " + run_out);
  CHECK(over.code == 2);
  CHECK_THAT(over.out, Catch::Contains("'" + run_out + "' belongs to the file of a run of the model '"));
  CHECK(H5File::open_read(run_out).exists("/summary"));
  CHECK_FALSE(fs::exists(run_out + ".d"));
  // The run's default output is results/STEM-run.h5, apart from the study's results/NAME.h5.
  const auto help = sh("run --help");
  CHECK_THAT(help.out, Catch::Contains("results/STEM-run.h5"));
}

TEST_CASE("a study whose turn begins after its runs end is warned of by check, and its ok cases say so", "[cli][study]") {
  TempDir d("late-turn");
  // prescribed.yaml turns at 60 s; these runs end at 3 s.
  const std::string study = d.file("l.yaml", "name: l\nbase: " + kCfg + "\nset: {simulation.duration_s: 3}\n"
                                             "design: list\nfactors:\n  - {key: tow_point.speed_kn, values: [9, 10]}\n");
  const auto check = sh("check " + study);
  CHECK(check.code == 0);
  CHECK_THAT(check.out, Catch::Contains("warning: in 2 of 2 cases the turn begins at or after the run's end"));
  REQUIRE(sh("study " + study + " -q -o " + (d / "l.h5")).code == 0);
  const auto reasons = H5File::open_read(d / "l.h5").read_strings("/results/reason");
  REQUIRE(reasons.size() == 2);
  for (const std::string& r : reasons) CHECK_THAT(r, Catch::StartsWith("warning: the turn begins at 60 s (tow_point.turn.start_s)"));
}

TEST_CASE("a case whose trim leaves a set point unreached ends ok with the trim's warning as its reason", "[cli][study]") {
  // The envelope's case 597: 80 m on 100 m of cable at 7.5 kn needs 14.9 deg of Aurora's 15 deg wing, in
  // its depth integral's rounded corner; the towfish flies at 79.69 m, and the case read `ok` with no reason.
  // The calibrated RMV depth loop (ki 0) leaves its steady error by design, and is not reported.
  TempDir d("shortfall");
  const std::string def = "name: shortfall\nbase: " + kCfg +
                          "\nset: {simulation.duration_s: 20, tow_point.turn.start_s: 10, tow_point.speed_kn: 7.5}\n"
                          "design: list\nfactors:\n"
                          "  - {key: towfish.control.depth_setpoint_m, values: [80, 40]}\n"
                          "  - {key: cable.length_m, values: [100, 100]}\n";
  const std::string out = d / "s.h5";
  REQUIRE(sh("study " + d.file("s.yaml", def) + " -q --fail-on none -o " + out).code == 0);
  const H5File f = H5File::open_read(out);
  const auto status = f.read_strings("/results/status"), reason = f.read_strings("/results/reason");
  REQUIRE(status.size() == 2);
  CHECK(status[0] == "ok");
  CHECK_THAT(reason[0], Catch::StartsWith("trim warning: the towfish's depth loop holds its trim command of 14.9") &&
                            Catch::Contains("(set point 80.00)"));
  CHECK(status[1] == "ok");
  CHECK(reason[1].empty());
  // towsim run says it too; the default tow (its RMV depth loop without integral) does not.
  const auto run = sh("run " + kCfg + " --set tow_point.speed_kn=7.5 --set cable.length_m=100 --set "
                      "towfish.control.depth_setpoint_m=80 --set simulation.duration_s=2 -o " + (d / "r.h5"));
  CHECK(run.code == 0);
  CHECK_THAT(run.out, Catch::Contains("warning: the trim it started from misses a set point: the towfish's depth loop"));
  const auto coupled = sh("run " + std::string(TOWSIM_CONFIG_DIR) + "/default.yaml --set simulation.duration_s=2 -o " +
                          (d / "c.h5"));
  CHECK(coupled.code == 0);
  CHECK_THAT(coupled.out, !Catch::Contains("misses a set point"));
}

TEST_CASE("a case's factor values are written exactly and as their keys read them", "[cli][study]") {
  // The shortest text that reads back as the same double, and whole numbers written out: to_chars' own
  // "1e+05" for 100000 made an integer key (cable.links) refuse its level.
  CHECK(towsim::exact_number_text(1.9) == "1.9");
  CHECK(towsim::exact_number_text(0.1) == "0.1");
  CHECK(towsim::exact_number_text(100000.0) == "100000");
  CHECK(towsim::exact_number_text(-3.0) == "-3");
  CHECK(towsim::exact_number_text(1e300) == "1e+300");
  CHECK(std::stod(towsim::exact_number_text(0.1 + 0.2)) == 0.1 + 0.2);
  TempDir d("exact-levels");
  const std::string def = "name: links\nbase: " + kCfg + "\ndesign: list\nfactors:\n  - {key: cable.links, values: [10, 100000]}\n";
  const auto c = sh("check " + d.file("s.yaml", def));
  INFO(c.out);
  CHECK_THAT(c.out, !Catch::Contains("must be an integer"));
}
