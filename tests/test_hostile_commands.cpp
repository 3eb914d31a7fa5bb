// Hostile command lines (issue 11) for every subcommand, on real run and study files: options out of range,
// quantities and factors a file does not hold, files of the wrong kind, outputs that are devices or FIFOs,
// and a configuration `name:` that tries to leave the output folder or to run a shell command.
#include <catch2/catch.hpp>
#include <sys/stat.h>

#include <filesystem>

#include "hostile_support.hpp"

namespace fs = std::filesystem;

namespace {

using towsim::test::HostileCase;

const std::string kConfigs = TOWSIM_CONFIG_DIR;
const std::string kStudies = kConfigs + "/../studies";
const std::string kPrescribed = kConfigs + "/prescribed.yaml";
const std::string kFigure8 = kConfigs + "/figure8.yaml";
const std::string kShort = " --set simulation.duration_s=10";

std::string study_text(const std::string& name, const std::string& body) {
  return "name: " + name + "\nbase: " + kPrescribed + "\nset: {simulation.duration_s: 2}\n" + body;
}

// A run file, a list study, a 2 x 2 grid and a Saltelli study, made once for the corpus (minutes under ASan).
struct Files {
  towsim::test::TempDir d{"commands"};
  std::string run = d / "run.h5", list = d / "list.h5", grid = d / "grid.h5", saltelli = d / "saltelli.h5";
  std::string list_yaml, fifo = d / "fifo", not_h5;
  Files() {
    list_yaml = d.file("list.yaml", study_text("list", "design: list\nfactors:\n  - {key: tow_point.speed_kn, values: [9, 10]}\n"));
    const std::string grid_yaml = d.file("grid.yaml", study_text("grid", "design: grid\nfactors:\n  - {key: tow_point.speed_kn, values: [9, 10]}\n"
                                                                         "  - {key: towfish.mass_kg, values: [520, 540]}\n"));
    const std::string saltelli_yaml = d.file(
        "saltelli.yaml", study_text("saltelli", "design: saltelli\nsamples: 4\nfactors:\n"
                                                "  - {key: tow_point.speed_kn, distribution: {type: uniform, low: 9, high: 10}}\n"
                                                "  - {key: towfish.mass_kg, distribution: {type: uniform, low: 500, high: 520}}\n"));
    not_h5 = d.file("not.h5", "this is not HDF5\n");
    REQUIRE(towsim::test::towsim_cli("run " + kPrescribed + " --set simulation.duration_s=20 -o " + run, 300).code == 0);
    REQUIRE(towsim::test::towsim_cli("study " + list_yaml + " -q -j 1 -o " + list, 300).code == 0);
    REQUIRE(towsim::test::towsim_cli("study " + grid_yaml + " -q -j 1 -o " + grid, 300).code == 0);
    REQUIRE(towsim::test::towsim_cli("study " + saltelli_yaml + " -q -j 1 -o " + saltelli, 600).code == 0);
    REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
  }
};

}  // namespace

TEST_CASE("hostile command lines: every subcommand refuses what it cannot do, with the option and the value",
          "[cli][hostile]") {
  const Files f;
  const std::string not_regular = "' exists and is not a regular file";
  const std::string extra = "The following argument was not expected: --bogus";
  const std::string tension = "tension_top_turn_max";
  const std::string xy = " --x tow_point.speed_kn --y towfish.mass_kg";
  const std::vector<HostileCase> corpus = {
      // run, trim, check
      {"run " + kPrescribed + kShort + " -o " + f.fifo, 2, "-o: '" + f.fifo + not_regular},
      {"run " + kConfigs, 2, "config: File is actually a directory"},
      {"run /dev/null", 2, "'/dev/null': not a regular file"},
      {"run " + kPrescribed + " --json", 2, "The following argument was not expected: --json"},
      {"run " + kPrescribed + " --shard 1/2", 2, "were not expected"},
      {"run " + kPrescribed + " --set", 2, "--set: 1 required TEXT missing"},
      {"run " + kPrescribed + " --set ''", 2, "--set: key '': expected key.path=value"},
      {"run " + kPrescribed + " --bogus", 2, extra},
      {"trim " + kPrescribed + " -o x.h5", 2, "were not expected"},
      {"trim " + kPrescribed + " --set simulation.integrator=euler", 2,
       "key 'simulation.integrator' = 'euler': must be one of: rk4, dopri5, ros2, esdirk3"},
      {"trim " + kPrescribed + " --json --set cable.links=0", 2, "key 'cable.links' = '0': must be in [1, 100000]"},
      {"trim " + kPrescribed + " --bogus", 2, extra},
      {"check " + kPrescribed + " " + kPrescribed, 2, "The following argument was not expected"},
      {"check " + kPrescribed + " --bogus", 2, extra},
      // preview, summary
      {"preview " + kPrescribed + " -o " + (f.d / "w.csv"), 2, "no waypoints to preview"},
      {"preview " + kFigure8 + " -o " + f.fifo, 2, "-o: '" + f.fifo + not_regular},
      {"preview " + kFigure8 + " -o ''", 2, "-o: the output file name is empty"},
      {"preview " + kFigure8 + " -o " + (f.d / "no/such/folder/w.csv"), 6, "error: output not written: cannot write"},
      {"preview " + kFigure8 + " --set vehicle.guidance.figure8.waypoint_spacing_m=1e-9 -o " + (f.d / "w.csv"), 2,
       "the pattern would have more than 1000000 waypoints"},
      {"preview " + kFigure8 + " -o " + (f.d / "w.csv") + " --png ''", 2, "--png: the output file name is empty"},  // (was skipped)
      {"preview " + kFigure8 + " --bogus", 2, extra},
      {"summary " + f.list, 1, "not a run file with a summary (written by towsim run of this version); it is a study file: 'towsim table "},
      {"summary " + f.not_h5, 1, "file signature not found"},
      {"summary " + f.run + " --bogus", 2, extra},
      // table
      {"table " + f.list + " --quantities ''", 2, "--quantities wants 'all' or a comma-separated list of quantities"},
      {"table " + f.list + " --quantities nosuch", 2, "no quantity 'nosuch' in " + f.list + " (quantities:"},
      {"table " + f.list + " --quantities " + tension + ",,", 2, "no quantity '' in"},
      {"table " + f.list + " --units furlong", 2, "--units: furlong not in {si,trials}"},
      {"table " + f.run, 1, "is a run file (towsim run), not a study file"},
      {"table " + f.not_h5, 1, "file signature not found"},
      {"table " + f.list + " --trials", 1, "has no factor towfish.control.depth_setpoint_m"},
      {"table " + f.saltelli + " --stats --exceed nosuch=3", 2, "no quantity 'nosuch'"},
      {"table " + f.list + " --bogus", 2, extra},
      // envelope
      {"envelope " + f.grid + " --x tow_point.speed_kn --y tow_point.speed_kn --z " + tension, 2,
       "--x and --y are both 'tow_point.speed_kn'"},
      {"envelope " + f.grid + " --x tow_point.speed_kn --y nosuch --z " + tension, 2, "no factor 'nosuch' in study grid"},
      {"envelope " + f.grid + xy + " --z nosuch", 2, "no quantity 'nosuch' in"},
      {"envelope " + f.grid + xy + " --z " + tension + " --reduce avg", 2, "--reduce: avg not in {max,min}"},
      {"envelope " + f.grid + xy + " --z " + tension + " --units furlong", 2, "--units: furlong not in {si,trials}"},
      {"envelope " + f.grid + xy + " --z " + tension + " -o ''", 2, "-o: the output file name is empty"},
      {"envelope " + f.grid + xy + " --z " + tension + " -o " + f.fifo, 2, "-o: '" + f.fifo + not_regular},
      {"envelope " + f.grid + xy + " --z " + tension + " --png ''", 2, "--png: the output file name is empty"},
      {"envelope " + f.run + xy + " --z " + tension, 1, "is a run file (towsim run), not a study file"},
      {"envelope " + f.saltelli + xy + " --z " + tension, 1, "is a saltelli design: its cases are samples"},
      {"envelope " + f.grid + xy, 2, "--z is required"},
      // sobol
      {"sobol " + f.list + " --z " + tension, 1, "Sobol indices need a study with design: saltelli"},
      {"sobol " + f.saltelli + " --z nosuch", 2, "no quantity 'nosuch' in"},
      {"sobol " + f.saltelli + " --z " + tension + " --max-width 0", 2, "--max-width: wants a positive number, got '0'"},
      {"sobol " + f.saltelli + " --z " + tension + " --max-width nan", 2, "--max-width: wants a positive number, got 'nan'"},
      {"sobol " + f.saltelli + " --z " + tension + " --max-width -1", 2, "--max-width: wants a positive number, got '-1'"},
      {"sobol " + f.saltelli + " --z " + tension + " --max-width 1e999", 2, "--max-width: wants a positive number, got '1e999'"},
      {"sobol " + f.saltelli + " --z " + tension + " --bootstrap 1.5", 2, "--bootstrap: wants a whole number from 0 to 100000"},
      // A flag takes no value (CLI11 read --allow-large=3 as true).
      {"study " + f.list_yaml + " --allow-large=3", 2, "--allow-large is a flag and takes no value (give it alone)"},
      {"study " + f.list_yaml + " --resume=false", 2, "--resume is a flag and takes no value"},
      // CLI11 read -q=1 as -q and then '-=1' ("The following argument was not expected: -=1").
      {"study " + f.list_yaml + " -q=1", 2, "'-q=1': a short option takes no '=' (a flag alone, as '-q'; a value after a space, as '-q 1')"},
      {"study " + f.list_yaml + " -j=2", 2, "'-j=2': a short option takes no '='"},
      {"sobol " + f.run + " --z " + tension, 1, "is a run file (towsim run), not a study file"},
      // case
      {"case " + f.list + " -1", 2, "wants a whole number from 0 to 9999999, got '-1'"},
      {"case " + f.list + " 99", 2, "case 99 is not in " + f.list + " (cases 0 to 1)"},
      {"case " + f.list + " abc", 2, "wants a whole number from 0 to 9999999, got 'abc'"},
      {"case " + f.list + " 1e3", 2, "wants a whole number from 0 to 9999999, got '1e3'"},
      // (was read as the largest long long and reported as case 9223372036854775807)
      {"case " + f.list + " 99999999999999999999", 2, "got '99999999999999999999'"},
      {"case " + f.run + " 0", 1, "is a run file (towsim run), not a study file"},
      {"case " + f.list, 2, "id is required"},
      {"case " + f.list + " 0 --bogus", 2, extra},
      // plot
      {"plot " + f.list + " --case -5", 2, "--case: wants a whole number from 0 to 9999999, got '-5'"},  // (plotted every case)
      {"plot " + f.list + " --case 99", 2, "case 99 is not in " + f.list},
      {"plot " + f.run + " --times nan", 2, "--times: nan s is outside the cable shapes of " + f.run + " (0 to 20 s)"},
      {"plot " + f.run + " --times -1", 2, "--times: -1 s is outside the cable shapes"},
      {"plot " + f.run + " --times 1e9", 2, "--times: 1e+09 s is outside the cable shapes"},
      {"plot " + f.run + " --times a,b", 2, "--times"},
      {"plot " + f.list + " --times 3", 2, "--times picks cable shapes of a run file"},
      {"plot " + f.run + " --case 0", 2, "--case picks a case of a study file"},
      {"plot " + f.list + " --x tow_point.speed_kn", 2, "an envelope map needs --x, --y and --z"},
      {"plot " + f.run + " --reduce max", 2, "--reduce goes with an envelope map"},
      {"plot " + f.run + " --x a --y b --z c", 2, "--x/--y/--z map a study file"},
      {"plot " + f.run + " -o ''", 2, "-o: the output file name is empty"},
      {"plot " + f.not_h5, 1, "file signature not found"},
      {"plot " + f.run + " --bogus", 2, extra},
      // merge
      {"merge " + (f.d / "m.h5") + " " + (f.d / "nosuch.h5"), 1, "shard " + (f.d / "nosuch.h5") + " does not exist"},
      {"merge " + (f.d / "m.h5") + " " + f.run, 1, "is a run file (towsim run), not a study file: 'towsim merge'"},
      {"merge " + (f.d / "m.h5") + " " + f.list + " " + f.grid, 1, "belongs to a different study"},
      {"merge " + (f.d / "m.h5"), 2, "shards is required"},
      {"merge " + f.fifo + " " + f.list, 2, "merge OUTPUT: '" + f.fifo + not_regular},
      {"merge " + (f.d / "m.h5") + " " + f.list + " --bogus", 2, extra},
      // calibrate, uncertainty, figures
      {"calibrate " + kStudies + "/calibration.yaml -j -1", 2, "--jobs: wants a whole number from 0 to 1024, got '-1'"},
      {"calibrate " + kStudies + "/calibration.yaml --max-evaluations 0", 2,
       "--max-evaluations: wants a whole number from 1 to 100000, got '0'"},
      {"calibrate " + kStudies + "/calibration.yaml -o ''", 2, "-o: the output file name is empty"},
      {"calibrate " + kStudies + "/calibration.yaml --evaluate-only -o " + f.fifo, 2, "-o: '" + f.fifo + not_regular},
      {"calibrate " + kStudies + "/table1.yaml --evaluate-only", 2,
       "table1.yaml is a study definition (it has 'base', 'factors' or 'design'), not a calibration definition: run it with 'towsim study "},
      {"calibrate " + kStudies + "/calibration.yaml --bogus", 2, extra},
      // A definition of one kind given to another kind's command: which command runs it.
      {"run " + kStudies + "/default.yaml", 2, "default.yaml is a study definition (it has 'base', 'factors' or "
                                               "'design'), not a run configuration: run it with 'towsim study "},
      {"trim " + kStudies + "/calibration.yaml", 2, "is a calibration definition (it has 'parameters' or 'targets'), "
                                                    "not a run configuration: run it with 'towsim calibrate "},
      {"study " + kPrescribed, 2, "prescribed.yaml is a run configuration (it has 'simulation', 'cable' or 'vehicle', "
                                  "and no 'base', 'factors' or 'design'), not a study definition: run it with 'towsim run "},
      {"preview " + kStudies + "/table1.yaml", 2, "not a run configuration: run it with 'towsim study "},
      {"uncertainty " + kStudies + "/table1-uncertainty.yaml --cases " + kStudies + "/table1.yaml -j two", 2,
       "--jobs: wants a whole number from 0 to 1024, got 'two'"},
      // (std::filesystem's own text, "cannot create directories: Invalid argument []", exit 1)
      {"uncertainty " + kStudies + "/table1-uncertainty.yaml --cases " + kStudies + "/table1.yaml -o ''", 2,
       "-o: the output folder name is empty"},
      {"uncertainty " + kStudies + "/table1.yaml --cases " + kStudies + "/table1.yaml", 2, "design list is not sampled"},
      {"uncertainty " + kStudies + "/table1-uncertainty.yaml --cases " + kStudies + "/table1.yaml --quantities bogus", 2,
       "bogus is not a Table 1 quantity"},
      {"uncertainty " + kStudies + "/table1-uncertainty.yaml --cases " + kStudies + "/table1-uncertainty.yaml", 2,
       "the trials cases must be a list study"},
      {"uncertainty " + kStudies + "/table1-uncertainty.yaml --cases " + kStudies + "/table1.yaml --bogus", 2, extra},
      {"uncertainty " + kStudies + "/table1-uncertainty.yaml", 2, "--cases is required"},
      {"figures " + f.run + " --case 0", 2, "--case picks cases of a study file"},
      {"figures " + f.list + " --case 99", 2, "case 99 is not in " + f.list},
      {"figures " + f.list + " --uncertainty " + (f.d / "nosuch.csv"), 2, "--uncertainty: File does not exist"},
      {"figures " + f.list + " -o ''", 2, "-o: the output folder name is empty"},
      {"figures " + f.list + " --bogus", 2, extra},
      // study
      {"study " + f.list_yaml + " --fail-on bogus", 2, "--fail-on wants 'none' or a comma-separated list"},
      {"study " + f.list_yaml + " --fail-on ''", 2, "--fail-on wants 'none' or a comma-separated list"},
      {"study " + f.list_yaml + " --fail-on error,,diverged", 2, "got 'error,,diverged'"},
      {"study " + f.list_yaml + " -j 0x10", 2, "--jobs: wants a whole number from 0 to 1024, got '0x10'"},
      {"study " + f.list_yaml + " --set tow_point.speed_kn=5", 2, "key 'tow_point.speed_kn' = '5': is a factor of the study"},
      {"study " + f.list_yaml + " -q --set 'cable.li nks=5' -o " + (f.d / "s.h5"), 2, "may hold only letters, digits"},
      {"study " + f.list_yaml + " -q -o " + f.fifo, 2, "-o: '" + f.fifo + not_regular},
      {"study " + (f.d / "nosuch.yaml"), 2, "study: File does not exist"},
      {"study " + f.list_yaml + " --bogus", 2, extra},
  };
  towsim::test::expect_all(corpus);
  CHECK(!fs::exists(f.d / "s.h5"));
  CHECK(!fs::exists(f.d / "m.h5"));
}

TEST_CASE("a configuration's name can neither leave the output folder nor run a command", "[cli][hostile]") {
  towsim::test::TempDir d("names");
  fs::create_directories(d.path / "a" / "b");
  const std::string marker = d / "ran";
  const std::string escape = d.file("a/b/escape.yaml", "include: " + kFigure8 + "\nname: ../../escaped\n");
  const std::string quote = d.file("a/b/quote.yaml", "include: " + kFigure8 + "\nname: \"x'; touch " + marker + "; echo '\"\n");
  // The default output is results/<configuration file stem>-waypoints.csv in the working folder.
  const auto in_b = [&](const std::string& args) {
    return towsim::test::shell("sh -c 'cd " + (d / "a/b") + " && " + TOWSIM_BINARY + " " + args + "'", 60);
  };
  const auto p = in_b("preview escape.yaml");
  INFO(p.out);
  CHECK(p.code == 0);
  CHECK(fs::exists(d.path / "a" / "b" / "results" / "escape-waypoints.csv"));
  CHECK(!fs::exists(d.path / "escaped-waypoints.csv"));
  // The plot's title holds the name: the name reaches python3 as one quoted argument, not as shell text.
  const auto q = towsim::test::towsim_cli("preview " + quote + " -o " + (d / "q.csv") + " --png " + (d / "q.png"), 120);
  INFO(q.out);
  CHECK(q.code == 0);
  CHECK(!fs::exists(marker));
}
