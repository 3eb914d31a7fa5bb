// What users expect of every program (issue 10, items 3 and 9): --version (also written into every output
// file), --help on standard output with exit 0 for every command and towsim-mpi, progress lines off a
// terminal, and `towsim plot` for runs, study cases and envelope maps.
#include <catch2/catch.hpp>
#include <cstdlib>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>

#include "support.hpp"
#include "towsim/git_commit.hpp"
#include "towsim/io/h5_file.hpp"

namespace fs = std::filesystem;
using towsim::io::H5File;
using towsim::test::TempDir;

namespace {

const auto sh = [](const std::string& args, int seconds = 60) { return towsim::test::towsim_cli(args, seconds); };
const std::string kCfg = std::string(TOWSIM_CONFIG_DIR) + "/prescribed.yaml";
const std::string kVersion = std::string("towsim ") + TOWSIM_VERSION + " (git " + TOWSIM_GIT_COMMIT + ")";

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A PNG file that carries the program's version in its Software text chunk.
void check_png(const std::string& path) {
  INFO(path);
  REQUIRE(fs::exists(path));
  const std::string b = bytes_of(path);
  CHECK(b.substr(0, 8) == "\x89PNG\r\n\x1a\n");
  CHECK(b.size() > 5000);
  CHECK(b.find(kVersion) != std::string::npos);
}

}  // namespace

TEST_CASE("towsim --version prints the version and git commit, which every output file records", "[cli][version]") {
  const auto v = towsim::test::towsim_cli("--version", 10, false);
  CHECK(v.code == 0);
  CHECK(v.out == kVersion + "\n");
  TempDir d("version");
  REQUIRE(sh("run " + kCfg + " --set simulation.duration_s=1 -o " + (d / "r.h5")).code == 0);
  CHECK(H5File::open_read(d / "r.h5").attr_string("/", "source") == kVersion);
  const std::string study = d.file("s.yaml", "name: s\nbase: " + kCfg +
                                                 "\nset: {simulation.duration_s: 1}\n"
                                                 "design: list\nfactors:\n  - {key: tow_point.speed_kn, values: [9]}\n");
  REQUIRE(sh("study " + study + " -q -o " + (d / "s.h5")).code == 0);
  const H5File s = H5File::open_read(d / "s.h5");
  CHECK(s.attr_string("/", "source") == kVersion);
  CHECK(s.attr_string("/", "git_commit") == TOWSIM_GIT_COMMIT);
  CHECK(H5File::open_read(d / "s.h5.d/case_00000000.h5").attr_string("/", "source") == kVersion);
}

TEST_CASE("the commit a build records is the source tree's HEAD at build time, not at configure time", "[cli][version]") {
  // Resume fingerprints carry the program id (commit included): a stale commit would let a rebuilt
  // program trust the old program's case files. The development build tree recorded the commit of its
  // configure run (4f31cd549653, 11 commits behind HEAD) until the commit became a build-time header.
  FILE* p = popen(("git -C '" + std::string(TOWSIM_SOURCE_DIR) + "' rev-parse --short=12 HEAD 2>/dev/null").c_str(), "r");
  REQUIRE(p);
  char buf[64] = {0};
  const bool got = std::fgets(buf, sizeof buf, p) != nullptr;
  pclose(p);
  std::string head = got ? buf : "";
  while (!head.empty() && (head.back() == '\n' || head.back() == '\r')) head.pop_back();
  if (head.empty()) {
    // A source tree without git: a digest of its sources (cmake/write_git_commit.cmake).
    CHECK(std::string(TOWSIM_GIT_COMMIT).rfind("unversioned-", 0) == 0);
    return;
  }
  // A tree with uncommitted changes builds "<commit>-dirty-<digest of git diff HEAD>": two such builds differ.
  const bool dirty =
      std::system(("git -C '" + std::string(TOWSIM_SOURCE_DIR) + "' diff --quiet HEAD 2>/dev/null").c_str()) != 0;
  INFO("the build records " << TOWSIM_GIT_COMMIT << ", the source tree is at " << head << (dirty ? " with changes" : "")
                             << ": build again after a commit or an edit (cmake --build) before testing");
  const std::string commit = TOWSIM_GIT_COMMIT;
  if (!dirty) {
    CHECK(commit == head);
    return;
  }
  REQUIRE(commit.size() == head.size() + 15);
  CHECK(commit.substr(0, head.size() + 7) == head + "-dirty-");
  CHECK(commit.find_first_not_of("0123456789abcdef", head.size() + 7) == std::string::npos);
}

TEST_CASE("a turn that begins after the run's end is warned of by towsim check and towsim run", "[cli][phases]") {
  // The run ended ok with every turn value NaN and no word why.
  TempDir d("late-turn");
  const std::string coupled = std::string(TOWSIM_CONFIG_DIR) + "/default.yaml";
  const auto run = sh("run " + coupled + " --set simulation.duration_s=20 --set vehicle.guidance.turn.start_s=500 -o " +
                      (d / "r.h5"));
  CHECK(run.code == 0);
  CHECK_THAT(run.out, Catch::Contains("warning: the turn begins at 500 s (vehicle.guidance.turn.start_s), not before "
                                      "the run's end at 20 s (simulation.duration_s)"));
  const auto check = sh("check " + kCfg + " --set tow_point.turn.start_s=300");
  CHECK(check.code == 0);
  CHECK_THAT(check.out, Catch::Contains("warning: the turn begins at 300 s (tow_point.turn.start_s)"));
  // A run that failed before its end says why, not that it would not have turned either.
  const auto failed = sh("run " + coupled + " --set simulation.duration_s=60 --set vehicle.fuel.fill=5e-4 -o " + (d / "f.h5"));
  CHECK(failed.code == 3);
  CHECK_THAT(failed.out, Catch::Contains("out of fuel") && !Catch::Contains("the turn begins"));
  // A turn inside the run: no such warning.
  CHECK_THAT(sh("check " + kCfg).out, !Catch::Contains("the turn begins"));
}

TEST_CASE("towsim --help prints to standard output and exits 0 for every command and towsim-mpi", "[cli][help]") {
  for (const char* cmd : {"", "run", "trim", "check", "study", "merge", "case", "table", "envelope", "sobol", "plot"}) {
    const auto h = towsim::test::towsim_cli(std::string(cmd) + " --help", 10, false);
    INFO(cmd);
    CHECK(h.code == 0);
    CHECK_THAT(h.out, Catch::Contains("Usage:"));
  }
#ifdef TOWSIM_MPI_BINARY
  // Under ASan, OpenMPI's leaks at exit are suppressed by library (tests/sanitizers/lsan.supp) only when the
  // full allocation stacks are recorded; otherwise LeakSanitizer ends the process before stdout is flushed.
  const std::string mpi = "env ASAN_OPTIONS=fast_unwind_on_malloc=0 " + std::string(TOWSIM_MPI_BINARY);
  const auto m = towsim::test::shell(mpi + " --help", 20, false);
  CHECK(m.code == 0);
  CHECK_THAT(m.out, Catch::Contains("Usage:"));
  CHECK_THAT(m.out, Catch::Contains("--resume"));
  const auto mv = towsim::test::shell(mpi + " --version", 20, false);
  CHECK(mv.code == 0);
  CHECK(mv.out == kVersion + "\n");
  const auto bad = towsim::test::shell(mpi + " --frobnicate", 20);
  CHECK(bad.code == 2);
#endif
}

TEST_CASE("a study off a terminal prints a progress line every 3 s while it runs", "[cli][progress]") {
  TempDir d("progress");
  // About 8 s of work on one thread: 16 cases of 240 s at a 0.01 s step (0.5 s each).
  const std::string study = d.file("p.yaml", "name: p\nbase: " + kCfg +
                                                 "\nset: {simulation.duration_s: 240, simulation.integrator: rk4, simulation.step_s: 0.01}\n"
                                                 "design: grid\nfactors:\n"
                                                 "  - {key: tow_point.speed_kn, range: {from: 8, to: 10, count: 16}}\n");
  const auto r = sh("study " + study + " -j 1 -o " + (d / "p.h5"), 1800);  // (minutes under ASan: its lines count the same)
  REQUIRE(r.code == 0);
  const std::regex wall("in ([0-9.]+) s wall");
  std::smatch m;
  REQUIRE(std::regex_search(r.out, m, wall));
  const double seconds = std::stod(m[1]);
  std::size_t lines = 0, pos = 0;
  while ((pos = r.out.find("progress: ", pos)) != std::string::npos) ++lines, ++pos;
  INFO(r.out);
  CHECK(lines >= static_cast<std::size_t>(seconds / 3.0));  // one per 3 s, and the last at the end
  CHECK_THAT(r.out, Catch::Contains("progress: 16/16 done, 0 failed"));
  CHECK_THAT(r.out, Catch::Contains("s elapsed, ETA"));
}

TEST_CASE("towsim plot draws a run, a study case, every case and an envelope map", "[cli][plot]") {
  TempDir d("plot");
  REQUIRE(sh("run " + kCfg + " --set simulation.duration_s=30 --set tow_point.turn.start_s=10 -o " + (d / "r.h5"))
              .code == 0);
  const auto run = sh("plot " + (d / "r.h5") + " --times 0,20 --units trials");
  INFO(run.out);
  REQUIRE(run.code == 0);
  check_png(d / "r.png");
  check_png(d / "r-shape.png");
  const std::string study =
      d.file("g.yaml", "name: g\nbase: " + kCfg +
                           "\nset: {simulation.duration_s: 6, tow_point.turn.start_s: 2, "
                           "cable.length_m: 120}\ndesign: grid\nfactors:\n"
                           "  - {key: towfish.control.depth_setpoint_m, values: [60, 150]}\n"
                           "  - {key: tow_point.speed_kn, values: [8, 10]}\n");
  REQUIRE(sh("study " + study + " -q --fail-on none -o " + (d / "g.h5")).code == 0);
  REQUIRE(sh("plot " + (d / "g.h5") + " --case 1").code == 0);
  check_png(d / "g-case1.png");
  REQUIRE(sh("plot " + (d / "g.h5") + " -o " + (d / "all.png")).code == 0);
  check_png(d / "all.png");
  const auto map = sh("plot " + (d / "g.h5") +
                      " --x towfish.control.depth_setpoint_m --y tow_point.speed_kn --z tension_top_turn_max -o " +
                      (d / "map.png"));
  INFO(map.out);
  REQUIRE(map.code == 0);
  check_png(d / "map.png");
  // What cannot be drawn is said, not drawn.
  const auto none = sh("plot " + (d / "g.h5") + " --case 2");
  CHECK(none.code == 1);
  CHECK_THAT(none.out, Catch::Contains("nothing to plot: study g, case 2"));
  CHECK_THAT(none.out, Catch::Contains("infeasible"));
  const auto wrong = sh("plot " + (d / "r.h5") + " --case 1");
  CHECK(wrong.code == 2);
  CHECK_THAT(wrong.out, Catch::Contains("is a run file"));
}
