// Study engine end to end: study files (validation, expansion with ties), execution on 1 and 2 threads
// (identical results), shard + merge, resume after kill -9 at random moments, failed cases recorded, and
// the envelope map marking infeasible cells.
#include <catch2/catch.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "towsim/config/error.hpp"
#include "towsim/io/h5_file.hpp"
#include "towsim/study/executor.hpp"
#include "towsim/study/summaries.hpp"

using namespace towsim::study;
namespace fs = std::filesystem;

namespace {

// The temporary folders of this process, removed when it ends (ctest runs one test per process).
struct TempDirs {
  std::vector<fs::path> dirs;
  ~TempDirs() {
    std::error_code ec;
    for (const auto& d : dirs) fs::remove_all(d, ec);
  }
};
TempDirs temp_dirs;

fs::path temp_dir(const std::string& tag) {
  const fs::path d = fs::temp_directory_path() / ("towsim-study-" + tag + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  temp_dirs.dirs.push_back(d);
  return d;
}

// Lines in a case folder's ledger that record a finished case (not the '#' run headers).
std::size_t ledger_cases(const std::string& dir) {
  std::ifstream in(dir + "/ledger.txt");
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) n += !line.empty() && line[0] != '#';
  return n;
}

// A study file in `dir` over the default Aurora case, with short runs.
std::string write_study(const fs::path& dir, const std::string& body, const std::string& duration = "20",
                        const std::string& more_sets = "") {
  const std::string text = "name: t\nbase: " + std::string(TOWSIM_CONFIG_DIR) + "/prescribed.yaml\n" +
                           "set: {simulation.duration_s: " + duration + ", tow_point.turn.start_s: 5" + more_sets + "}\n" + body;
  const fs::path p = dir / "study.yaml";
  std::ofstream(p) << text;
  return p.string();
}

const std::string kGrid =
    "design: grid\nfactors:\n"
    "  - {key: towfish.control.depth_setpoint_m, values: [60, 80]}\n"
    "  - {key: tow_point.speed_kn, values: [9, 10]}\n"
    "  - {key: cable.length_m, tie: {to: towfish.control.depth_setpoint_m, scale: 2.5}}\n";

// Every dataset of a study file except the wall times, as raw doubles or strings.
void require_same_results(const std::string& a, const std::string& b) {
  const auto fa = towsim::io::H5File::open_read(a), fb = towsim::io::H5File::open_read(b);
  REQUIRE(fa.read_ints("/case") == fb.read_ints("/case"));
  REQUIRE(fa.read_strings("/results/status") == fb.read_strings("/results/status"));
  REQUIRE(fa.read_strings("/results/reason") == fb.read_strings("/results/reason"));
  for (const auto& k : fa.read_strings("/factor_keys"))
    REQUIRE(fa.read_doubles("/factors/" + k) == fb.read_doubles("/factors/" + k));
  for (const char* q : {"tension_top_level", "tension_top_turn_min", "tension_top_turn_max", "depth_turn_max",
                        "speed_turn_min", "roll_turn_max_abs", "steps_accepted", "steps_rejected",
                        "newton_failures", "step_min", "step_max"}) {
    const auto va = fa.read_doubles(std::string("/results/") + q), vb = fb.read_doubles(std::string("/results/") + q);
    REQUIRE(va.size() == vb.size());
    for (std::size_t i = 0; i < va.size(); ++i)  // bit-identical (NaN for failed cases on both sides)
      REQUIRE((va[i] == vb[i] || (std::isnan(va[i]) && std::isnan(vb[i]))));
  }
  for (const char* c : {"tension_top", "depth", "roll"})
    for (const char* part : {"_min", "_time_of_min", "_max", "_time_of_max"}) {
      const std::string p = std::string("/extrema/") + c + part;
      REQUIRE(fa.read_doubles(p) == fb.read_doubles(p));
    }
}


ExecOptions options(const std::string& out, int jobs) {
  ExecOptions o;
  o.output = out;
  o.jobs = jobs;
  o.progress = false;
  return o;
}

// Runs study s on 1 and on 2 threads into d and requires the two files to hold the same results.
void require_same_on_1_and_2_threads(const StudyDef& s, const fs::path& d) {
  const auto r1 = run_study(s, options((d / "j1.h5").string(), 1));
  const auto r2 = run_study(s, options((d / "j2.h5").string(), 2));
  REQUIRE(r1.complete);
  REQUIRE(r2.complete);
  CHECK(r1.failed == 0);
  require_same_results((d / "j1.h5").string(), (d / "j2.h5").string());
}

}  // namespace

TEST_CASE("study files expand into a stable case table with tied factors", "[study][engine]") {
  const fs::path d = temp_dir("expand");
  const StudyDef s = load_study(write_study(d, kGrid));
  const CaseTable t = expand(s);
  REQUIRE(t.rows.size() == 4);
  REQUIRE(t.keys == std::vector<std::string>{"towfish.control.depth_setpoint_m", "tow_point.speed_kn", "cable.length_m"});
  CHECK(t.rows[0] == std::vector<double>{60, 9, 150});
  CHECK(t.rows[1] == std::vector<double>{60, 10, 150});
  CHECK(t.rows[3] == std::vector<double>{80, 10, 200});
  const auto o = case_overrides(s, t, 3);
  CHECK(o.back() == "cable.length_m=200");
  CHECK(key_units("cable.length_m") == "m");
  CHECK(key_units("tow_point.speed_kn") == "knot");  // UDUNITS' name, which CF tools read
  CHECK(key_units("towfish.wing.lift_slope_per_rad") == "1/rad");
  CHECK(key_units("cable.loading.normal_drag_coeff") == "1");
  CHECK(key_units("vehicle.propulsion.governor.rpm_setpoint") == "rpm");  // the unit is the key's name
  // A range by step and by count.
  const StudyDef r = load_study(write_study(d, "design: grid\nfactors:\n  - {key: tow_point.speed_kn, range: {from: 6, to: 10, step: 0.5}}\n"
                                               "  - {key: towfish.mass_kg, range: {from: 500, to: 560, count: 4}}\n"));
  const CaseTable tr = expand(r);
  CHECK(tr.rows.size() == 36);
  CHECK(tr.rows[35] == std::vector<double>{10, 560});
  CHECK(tr.rows[1][1] == Approx(520.0));
}

TEST_CASE("bad study files: one error per class, naming file, line and key", "[study][engine][config]") {
  const fs::path d = temp_dir("bad");
  struct Bad {
    std::string body, key, message;
  };
  const std::vector<Bad> bad = {
      {"desing: grid\nfactors:\n  - {key: a.b, values: [1]}\n", "desing", "unknown key"},
      {"design: mesh\nfactors:\n  - {key: a.b, values: [1]}\n", "design", "must be one of"},
      {"design: grid\nsamples: 10\nfactors:\n  - {key: a.b, values: [1]}\n", "samples", "only sampled designs"},
      {"design: monte_carlo\nsamples: 10\nfactors:\n  - {key: a.b, distribution: {type: normal, mean: 1, sd: -1}}\n",
       "factors.0.distribution.sd", "must be > 0"},
      {"design: grid\nfactors:\n  - {key: a.b, range: {from: 1, to: 2, step: 1, count: 3}}\n", "factors.0.range.step",
       "exactly one of step and count"},
      {"design: grid\nfactors:\n  - {key: a.b, values: [1]}\n  - {key: c.d, tie: {to: x.y}}\n", "factors", "not a design factor"},
      {"design: grid\nfactors:\n  - {key: a.b, values: [1]}\n  - {key: a.b, values: [2]}\n", "factors.1.key", "appears twice"},
      {"design: grid\nfactors:\n  - {key: a.b, values: [one]}\n", "factors.0.values.0", "must be a number"},
  };
  for (const Bad& b : bad) {
    const std::string path = write_study(d, b.body);
    INFO(b.body);
    try {
      (void)load_study(path);
      FAIL("accepted a bad study file");
    } catch (const towsim::config::ConfigError& e) {
      bool found = false;
      for (const auto& p : e.problems())
        if (p.key == b.key && p.message.find(b.message) != std::string::npos) {
          found = true;
          CHECK(p.file == path);
        }
      INFO(e.what());
      CHECK(found);
    }
  }
  // A missing base file.
  std::ofstream(d / "nobase.yaml") << "base: nowhere.yaml\ndesign: grid\nfactors:\n  - {key: a.b, values: [1]}\n";
  CHECK_THROWS_WITH(load_study((d / "nobase.yaml").string()), Catch::Contains("file not found"));
}

TEST_CASE("a study gives the same results on 1 and 2 threads, and from shards merged", "[study][engine]") {
  const fs::path d = temp_dir("threads");
  const StudyDef s = load_study(write_study(d, kGrid));
  require_same_on_1_and_2_threads(s, d);
  // Two shards, then merge; a merge with a shard missing is refused with the missing case ids.
  ExecOptions a = options((d / "s1.h5").string(), 1), b = options((d / "s2.h5").string(), 1);
  a.shard = 1;
  a.shards = 2;
  b.shard = 2;
  b.shards = 2;
  REQUIRE(run_study(s, a).complete);
  CHECK_THROWS_WITH(merge_shards({(d / "s1.h5").string()}, (d / "m.h5").string()),
                    Catch::Contains("cases belong to none of the 1 shard files given"));
  REQUIRE(run_study(s, b).complete);
  merge_shards({(d / "s1.h5").string(), (d / "s2.h5").string()}, (d / "m.h5").string());
  require_same_results((d / "j1.h5").string(), (d / "m.h5").string());
  // The study file reads back: table quantities and histories with units.
  const auto res = read_study_results((d / "m.h5").string());
  CHECK(res.cases() == 4);
  CHECK(res.q.at("depth_level")[0] == Approx(60.0).margin(1e-6));
  const auto f = towsim::io::H5File::open_read((d / "m.h5").string());
  CHECK(f.attr_string("/results/tension_top_turn_max", "units") == "N");
  CHECK(f.attr_string("/factors/cable.length_m", "units") == "m");
  std::vector<std::size_t> dims;
  const auto hist = f.read_doubles("/histories/tension_top", &dims);
  REQUIRE(dims.size() == 2);
  CHECK(dims[0] == 4);
  CHECK(dims[1] == f.read_doubles("/histories/time").size());
  CHECK(f.attr_string("/histories/tension_top", "units") == "N");
  CHECK(hist[3 * dims[1]] == Approx(res.q.at("tension_top_level")[3]).epsilon(0.05));
}

// The implicit integrator in a study: each case is integrated by one thread with its own Newton matrix,
// so the results (and step statistics) are bit-identical whatever the thread count.
TEST_CASE("an esdirk3 study gives the same results on 1 and 2 threads", "[study][engine][implicit]") {
  const fs::path d = temp_dir("esdirk3");
  const StudyDef s = load_study(write_study(d, kGrid, "40", ", simulation.integrator: esdirk3"));
  require_same_on_1_and_2_threads(s, d);
  const auto res = read_study_results((d / "j1.h5").string());
  CHECK(res.q.at("steps_accepted")[0] > 0);
  CHECK(res.q.at("step_max")[0] > 0.05);  // larger than the fixed step of the base: the tolerance sets it
}

TEST_CASE("a Saltelli study gives Sobol indices of a Table 1 quantity", "[study][engine][sobol]") {
  const fs::path d = temp_dir("sobol");
  const StudyDef s = load_study(write_study(
      d, "design: saltelli\nsamples: 16\nseed: 3\nfactors:\n"
         "  - {key: towfish.control.depth_setpoint_m, distribution: {type: uniform, low: 60, high: 90}}\n"
         "  - {key: towfish.roll_damping_unused, distribution: {type: uniform, low: 0, high: 1}}\n"
         "  - {key: towfish.mass_kg, distribution: {type: uniform, low: 525, high: 535}}\n",
      "10"));
  CHECK(expand(s).rows.size() == 16 * 5);
  // The bogus key makes every case a configuration error: Sobol refuses, naming the failed case.
  REQUIRE(run_study(s, options((d / "bad.h5").string(), 2)).complete);
  CHECK_THROWS_WITH(study_sobol(read_study_results((d / "bad.h5").string()), "depth_level", 100),
                    Catch::Contains("failed"));
  // Depth set point against towfish mass: the level depth is the set point, so S1(depth) ~ 1, mass ~ 0.
  const StudyDef g = load_study(write_study(
      d, "design: saltelli\nsamples: 16\nseed: 3\nfactors:\n"
         "  - {key: towfish.control.depth_setpoint_m, distribution: {type: uniform, low: 60, high: 90}}\n"
         "  - {key: towfish.mass_kg, distribution: {type: uniform, low: 525, high: 535}}\n",
      "10"));
  REQUIRE(run_study(g, options((d / "ok.h5").string(), 2)).complete);
  const auto idx = study_sobol(read_study_results((d / "ok.h5").string()), "depth_level", 200);
  REQUIRE(idx.factors.size() == 2);
  CHECK(idx.factors[0].key == "towfish.control.depth_setpoint_m");
  CHECK(idx.factors[0].total == Approx(1.0).margin(0.05));
  CHECK(std::abs(idx.factors[1].total) < 0.01);
  const auto f = towsim::io::H5File::open_read((d / "ok.h5").string());
  CHECK(f.read_ints("/results/seed") == std::vector<long long>(64, 3));
}

#ifdef TOWSIM_MPI_BINARY
TEST_CASE("MPI master/worker with 2 ranks gives the same results", "[study][engine][mpi]") {
  const fs::path d = temp_dir("mpi");
  const std::string study = write_study(d, kGrid);
  REQUIRE(run_study(load_study(study), options((d / "j1.h5").string(), 1)).complete);
  // Loopback only; OpenMPI refuses root unless told (CI runs as root). Under ASan (debug-asan preset),
  // full unwinding lets the OpenMPI leak suppressions of tests/sanitizers/lsan.supp match (no effect
  // otherwise).
  const std::string cmd = "ASAN_OPTIONS=fast_unwind_on_malloc=0 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl=self,vader,tcp "
                          "OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo OMPI_MCA_rmaps_base_oversubscribe=1 " +
                          std::string(TOWSIM_MPIRUN) + " -n 2 " + TOWSIM_MPI_BINARY + " " + study + " -o " +
                          (d / "mpi.h5").string() + " > " + (d / "mpi.log").string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream log(d / "mpi.log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  INFO(text);
  REQUIRE(rc == 0);
  require_same_results((d / "j1.h5").string(), (d / "mpi.h5").string());
  // Rank 0 ran cases too, progress was reported, and the ranks shared one case folder (no .rank<r>.d left).
  CHECK_THAT(text, Catch::Matches("[\\s\\S]*run on 2 ranks: rank 0 [1-9][0-9]*, rank 1 [0-9]+[\\s\\S]*"));
  CHECK_THAT(text, Catch::Contains(" done, 0 failed"));
  for (const auto& e : fs::directory_iterator(d)) CHECK(e.path().string().find(".rank") == std::string::npos);
  CHECK(fs::exists(d / "mpi.h5.d" / "ledger.txt"));
}
#endif

TEST_CASE("a failing case is recorded with its reason and the study goes on", "[study][engine][failure]") {
  const fs::path d = temp_dir("fail");
  const StudyDef s = load_study(write_study(
      d,
      "design: list\nfactors:\n  - {key: simulation.step_s, values: [0.05, 5.0, 0.05, 0.05]}\n"
      "  - {key: towfish.control.depth_setpoint_m, values: [80, 80, 240, 400]}\n",
      "20", ", simulation.integrator: rk4"));
  const auto r = run_study(s, options((d / "f.h5").string(), 2));
  REQUIRE(r.complete);
  CHECK(r.failed == 3);
  const auto res = read_study_results((d / "f.h5").string());
  // 240 m: within the 253 m the cable reaches, but no steady tow holds it (the trim fails); 400 m: beyond
  // reach, refused by the loader's cross-check, and infeasible all the same (not an error).
  CHECK(res.status == std::vector<std::string>{"ok", "diverged", "infeasible", "infeasible"});
  CHECK_THAT(res.reason[1], Catch::Contains("cable"));
  CHECK_THAT(res.reason[2], Catch::Contains("cannot be reached"));
  CHECK_THAT(res.reason[3], Catch::Contains("deeper than the tow point depth plus the cable scope"));
  const auto f = towsim::io::H5File::open_read((d / "f.h5").string());
  // Only the run that failed in flight has a failure time; an ok or infeasible case has none (NaN, not 0 s).
  const auto failure_time = f.read_doubles("/results/failure_time");
  CHECK(std::isnan(failure_time[0]));
  CHECK(failure_time[1] > 0.0);
  CHECK(std::isnan(failure_time[2]));
  CHECK(std::isnan(failure_time[3]));
  // Histories: the diverged run's row ends in NaN, the successful one's does not; infeasible has none.
  std::vector<std::size_t> dims;
  const auto depth = f.read_doubles("/histories/depth", &dims);
  REQUIRE(dims.size() == 2);
  CHECK(!std::isnan(depth[dims[1] - 1]));
  CHECK(std::isnan(depth[2 * dims[1] - 1]));
  CHECK(std::isnan(depth[2 * dims[1]]));
  // Fail-fast stops before running everything (one thread, the diverging case second).
  ExecOptions ff = options((d / "ff.h5").string(), 1);
  ff.fail_fast = true;
  const auto rf = run_study(s, ff);
  CHECK(!rf.complete);
  CHECK(rf.failed == 1);
  CHECK(rf.ran == 2);  // the cases that ran, not the ones planned
  // The envelope marks the infeasible cell.
  const auto e = envelope(res, "simulation.step_s", "towfish.control.depth_setpoint_m", "tension_top_level", "max");
  CHECK(e.state[0][1] == "diverged");
  CHECK(e.state[1][0] == "infeasible");
  CHECK(e.state[2][0] == "infeasible");
  CHECK(e.state[0][0] == "ok");
}

TEST_CASE("a study killed at random moments resumes to the uninterrupted result", "[study][engine][resume]") {
  const fs::path d = temp_dir("resume");
  const std::string study =
      write_study(d, "design: grid\nfactors:\n  - {key: towfish.control.depth_setpoint_m, values: [50, 60, 70, 80]}\n"
                     "  - {key: tow_point.speed_kn, values: [8, 9, 10]}\n", "60");
  const std::string ref = (d / "ref.h5").string(), out = (d / "out.h5").string();
  REQUIRE(run_study(load_study(study), options(ref, 2)).complete);
  // Kill moments come from the study's own progress, not from wall-clock luck: each run is killed
  // after it has finished at least one more case (its ledger grew), plus a random 0-15 ms (cases take
  // ~25 ms in a release build, seconds under ASan), so it dies in the middle of the study, on a loaded
  // machine too.
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> extra_ms(0, 15);
  int kills = 0;  // runs actually ended by SIGKILL (not ones that had finished already)
  for (int attempt = 0; attempt < 6 && !fs::exists(out); ++attempt) {
    const std::size_t before = ledger_cases(case_dir(out));
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      if (!std::freopen("/dev/null", "w", stdout)) _exit(126);
      execl(TOWSIM_BINARY, TOWSIM_BINARY, "study", study.c_str(), "-j", "2", "-q", "-o", out.c_str(),
            attempt == 0 ? "-q" : "--resume", static_cast<char*>(nullptr));
      _exit(127);
    }
    int st = 0;
    bool ended = false;
    while (!ended && ledger_cases(case_dir(out)) <= before) {
      ended = waitpid(pid, &st, WNOHANG) == pid;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (!ended) {
      std::this_thread::sleep_for(std::chrono::milliseconds(extra_ms(rng)));
      kill(pid, SIGKILL);
      waitpid(pid, &st, 0);
    }
    if (WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL) ++kills;
    if (ledger_cases(case_dir(out)) >= 9) break;  // keep some cases for the final resume
  }
  // Finish whatever is left.
  ExecOptions o = options(out, 2);
  o.resume = true;
  const auto r = run_study(load_study(study), o);
  REQUIRE(r.complete);
  INFO("kills: " << kills << ", cases run by the final resume: " << r.ran);
  CHECK(kills >= 2);
  CHECK(r.ran >= 1);
  // Nothing a killed run left behind is half-written: every case file in the directory opens.
  for (const auto& e : fs::directory_iterator(case_dir(out)))
    if (e.path().extension() == ".h5") CHECK_NOTHROW(towsim::io::H5File::open_read(e.path().string()));
  require_same_results(ref, out);
  const auto ids = towsim::io::H5File::open_read(out).read_ints("/case");
  CHECK(ids == std::vector<long long>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11});
}

TEST_CASE("a study stopped by Ctrl-C says where its cases are, ends as SIGINT ends it, leaves no lock file, and resumes",
          "[study][engine][resume]") {
  const fs::path d = temp_dir("sigint");
  const std::string study =
      write_study(d, "design: grid\nfactors:\n  - {key: towfish.control.depth_setpoint_m, values: [50, 60, 70, 80]}\n"
                     "  - {key: tow_point.speed_kn, values: [8, 9, 10]}\n", "60");
  const std::string ref = (d / "ref.h5").string(), out = (d / "out.h5").string(), log = (d / "log").string();
  REQUIRE(run_study(load_study(study), options(ref, 2)).complete);
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    if (!std::freopen(log.c_str(), "w", stderr)) _exit(126);
    execl(TOWSIM_BINARY, TOWSIM_BINARY, "study", study.c_str(), "-j", "1", "-q", "-o", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  int st = 0;
  bool ended = false;
  while (!ended && ledger_cases(case_dir(out)) < 1) {
    ended = waitpid(pid, &st, WNOHANG) == pid;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (!ended) {
    kill(pid, SIGINT);
    waitpid(pid, &st, 0);
  }
  std::ifstream in(log);
  const std::string said((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  INFO(said);
  if (ended) WARN("the study ended before the signal; nothing to check");
  if (!ended) {
    CHECK(WIFSIGNALED(st));
    CHECK(WTERMSIG(st) == SIGINT);  // a shell sees 130
    CHECK_THAT(said, Catch::Contains("interrupted; the finished cases are kept in " + out +
                                     ".d: the same command with --resume goes on from them"));
    CHECK(!fs::exists(out));
    CHECK(!fs::exists(out + ".lock"));  // released as a normal end releases it
  }
  ExecOptions o = options(out, 2);
  o.resume = true;
  REQUIRE(run_study(load_study(study), o).complete);
  require_same_results(ref, out);
}

TEST_CASE("the envelope draws the power-limited region of a coupled study", "[study][engine][vehicle]") {
  // DOLPHIN Mk 2's engine gives 261 kW from 2700 rpm: a 3200 rpm set point is beyond the power curve
  // (the rack saturates from the trim on), 2300 rpm is well inside it.
  const fs::path d = temp_dir("power");
  const std::string text = "name: p\nbase: " + std::string(TOWSIM_CONFIG_DIR) + "/default.yaml\n" +
                           "set: {simulation.duration_s: 12, vehicle.guidance.turn.start_s: 6}\n"
                           "design: grid\nfactors:\n"
                           "  - {key: vehicle.propulsion.governor.rpm_setpoint, values: [2300, 3200]}\n"
                           "  - {key: towfish.control.depth_setpoint_m, values: [80, 100]}\n";
  std::ofstream(d / "study.yaml") << text;
  const StudyDef s = load_study((d / "study.yaml").string());
  REQUIRE(run_study(s, options((d / "p.h5").string(), 2)).complete);
  const auto res = read_study_results((d / "p.h5").string());
  const auto e = envelope(res, "vehicle.propulsion.governor.rpm_setpoint", "towfish.control.depth_setpoint_m",
                          "rpm_level", "max");
  for (std::size_t iy = 0; iy < 2; ++iy) {
    CHECK(e.state[iy][0] == "ok");
    CHECK(e.state[iy][1] == "ok");
    CHECK(e.power_limited[iy][0] == 0.0);
    CHECK(e.power_limited[iy][1] == 1.0);  // limited in every sample
    CHECK(e.value[iy][1] < 3200.0 * 0.99);
  }
  std::ostringstream csv;
  write_envelope_csv(e, csv);
  CHECK_THAT(csv.str(), Catch::StartsWith("vehicle.propulsion.governor.rpm_setpoint,towfish.control.depth_setpoint_m,"
                                          "max_rpm_level_rpm,state,power_limited_fraction,cases,failed\n"));
}

TEST_CASE("a fresh study run empties its own case folder and nothing else", "[study][engine]") {
  // Before, OUT.d was removed whatever it held: a user's file there went with it, without a word.
  const fs::path d = temp_dir("own-folder");
  const StudyDef s = load_study(write_study(d, "design: list\nfactors:\n  - {key: towfish.control.depth_setpoint_m, values: [60]}\n", "4"));
  const std::string out = (d / "out.h5").string();
  REQUIRE(run_study(s, options(out, 1)).complete);
  // Its own files (case files, ledger, a half-written .tmp): a fresh run clears them.
  std::ofstream(case_dir(out) + "/case_00000007.h5.tmp") << "half";
  REQUIRE(run_study(s, options(out, 1)).complete);
  CHECK(!fs::exists(case_dir(out) + "/case_00000007.h5.tmp"));
  // A file of the user's: refused, and kept.
  std::ofstream(case_dir(out) + "/notes.txt") << "keep";
  CHECK_THROWS_WITH(run_study(s, options(out, 1)), Catch::Contains("holds notes.txt, which is not a study's case file"));
  CHECK(fs::exists(case_dir(out) + "/notes.txt"));
  // OUT.d a plain file: refused, and kept.
  const std::string other = (d / "other.h5").string();
  std::ofstream(case_dir(other)) << "keep";
  CHECK_THROWS_WITH(run_study(s, options(other, 1)), Catch::Contains("exists and is not a folder"));
  CHECK(fs::is_regular_file(case_dir(other)));
}
