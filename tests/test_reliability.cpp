// Reliability of the study engine and the run output (issue 11): resume keeps only case files that read
// back whole and were made by the same configuration; one writer per output (lock); a full disk (a real
// RLIMIT_FSIZE in a child process) ends in one message and exit 6, never a crash or an unreadable file at
// a final path, and --resume with space restored gives the uninterrupted result.
#include <catch2/catch.hpp>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "towsim/io/h5_file.hpp"
#include "towsim/io/output_lock.hpp"
#include "towsim/study/executor.hpp"

using namespace towsim::study;
namespace fs = std::filesystem;

namespace {

// A temporary folder removed again when the test ends.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag)
      : path(fs::temp_directory_path() / ("towsim-rel-" + tag + "-" + std::to_string(getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

// rk4: the fixed-step integrator, for studies whose factor is its step.
std::string write_study(const TempDir& d, const std::string& body, const std::string& name = "study.yaml",
                        bool rk4 = false) {
  const std::string text = "name: t\nbase: " + std::string(TOWSIM_CONFIG_DIR) + "/prescribed.yaml\n" +
                           "set: {simulation.duration_s: 20, tow_point.turn.start_s: 5" +
                           (rk4 ? ", simulation.integrator: rk4" : "") + "}\n" + body;
  std::ofstream(d / name) << text;
  return d / name;
}

std::string grid(const std::string& depths, const std::string& output = "") {
  return "design: grid\nfactors:\n  - {key: towfish.control.depth_setpoint_m, values: [" + depths + "]}\n" +
         "  - {key: tow_point.speed_kn, values: [9, 10]}\n" + output;
}

ExecOptions options(const std::string& out, bool resume = false) {
  ExecOptions o;
  o.output = out;
  o.jobs = 2;
  o.progress = false;
  o.resume = resume;
  return o;
}

// Every dataset of two study files but the wall times, bit for bit.
void require_same(const std::string& a, const std::string& b) {
  const auto fa = towsim::io::H5File::open_read(a), fb = towsim::io::H5File::open_read(b);
  REQUIRE(fa.read_ints("/case") == fb.read_ints("/case"));
  REQUIRE(fa.read_strings("/results/status") == fb.read_strings("/results/status"));
  for (const auto& k : fa.read_strings("/factor_keys"))
    REQUIRE(fa.read_doubles("/factors/" + k) == fb.read_doubles("/factors/" + k));
  for (const char* q : {"tension_top_level", "tension_top_turn_max", "depth_level", "depth_turn_max", "roll_turn_max_abs"})
    REQUIRE(fa.read_doubles(std::string("/results/") + q) == fb.read_doubles(std::string("/results/") + q));
  REQUIRE(fa.read_doubles("/histories/time") == fb.read_doubles("/histories/time"));
  for (const char* c : {"tension_top", "depth"}) {
    const auto ha = fa.read_doubles(std::string("/histories/") + c), hb = fb.read_doubles(std::string("/histories/") + c);
    REQUIRE(ha.size() == hb.size());
    for (std::size_t i = 0; i < ha.size(); ++i) REQUIRE((ha[i] == hb[i] || (std::isnan(ha[i]) && std::isnan(hb[i]))));
  }
}

struct Child {
  int code = -1;    // exit code, or -1 when ended by a signal
  int signal = 0;
  std::string log;  // stdout + stderr
};

// Runs towsim with `args` in a child process whose files may not grow beyond `fsize_limit` bytes
// (0: no limit). towsim ignores SIGXFSZ itself (the child leaves it at its default), so that a write past
// the limit fails with EFBIG as on a full disk instead of killing it.
Child run_towsim(const std::vector<std::string>& args, const std::string& log, rlim_t fsize_limit = 0) {
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    if (!std::freopen(log.c_str(), "w", stdout) || dup2(fileno(stdout), 2) < 0) _exit(126);
    if (fsize_limit > 0) {
      signal(SIGXFSZ, SIG_DFL);
      const rlimit lim{fsize_limit, fsize_limit};
      if (setrlimit(RLIMIT_FSIZE, &lim) != 0) _exit(125);
    }
    std::vector<char*> argv{const_cast<char*>(TOWSIM_BINARY)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(TOWSIM_BINARY, argv.data());
    _exit(127);
  }
  int st = 0;
  waitpid(pid, &st, 0);
  Child c;
  if (WIFEXITED(st)) c.code = WEXITSTATUS(st);
  if (WIFSIGNALED(st)) c.signal = WTERMSIG(st);
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  c.log = ss.str();
  return c;
}

}  // namespace

TEST_CASE("resume re-runs exactly the cases whose configuration changed", "[study][resume][reliability]") {
  TempDir d("fp");
  const std::string out = d / "out.h5", ref = d / "ref.h5";
  REQUIRE(run_study(load_study(write_study(d, grid("50, 60"))), options(out)).complete);
  // Depth 60 -> 70: cases 2 and 3 (depth 60 before) are made by another configuration now.
  const StudyDef changed = load_study(write_study(d, grid("50, 70")));
  const ExecReport r = run_study(changed, options(out, true));
  REQUIRE(r.complete);
  CHECK(r.skipped == 2);
  CHECK(r.ran == 2);
  CHECK(r.stale == std::vector<std::uint64_t>{2, 3});
  REQUIRE(run_study(changed, options(ref)).complete);
  require_same(ref, out);
  const auto f = towsim::io::H5File::open_read(out);
  CHECK(f.read_doubles("/results/depth_level")[2] == Approx(70.0).margin(0.05));
  // Output rate 2 -> 4 Hz changes every case: all run again, histories on the new time axis.
  const StudyDef rate = load_study(write_study(d, grid("50, 70", "output: {rate_hz: 4}\n")));
  const ExecReport r4 = run_study(rate, options(out, true));
  CHECK(r4.stale.size() == 4);
  CHECK(r4.skipped == 0);
  CHECK(towsim::io::H5File::open_read(out).read_doubles("/histories/time").size() == 4 * 20 + 1);
  // The same study again: nothing runs.
  const ExecReport same = run_study(rate, options(out, true));
  CHECK(same.skipped == 4);
  CHECK(same.ran == 0);
  CHECK(same.stale.empty());
}

TEST_CASE("a changed base configuration is found by the fingerprint", "[study][resume][reliability]") {
  TempDir d("fpbase");
  const std::string base = d / "base.yaml";
  fs::copy_file(std::string(TOWSIM_CONFIG_DIR) + "/prescribed.yaml", base);
  // The copied base includes files relative to configs/: point the study at a wrapper including it.
  std::ofstream(d / "wrap.yaml") << "include: " << TOWSIM_CONFIG_DIR << "/prescribed.yaml\n";
  const std::string study_text = "name: t\nbase: wrap.yaml\nset: {simulation.duration_s: 10}\n"
                                 "design: list\nfactors:\n  - {key: tow_point.speed_kn, values: [9, 10]}\n";
  std::ofstream(d / "s.yaml") << study_text;
  const std::string out = d / "out.h5";
  REQUIRE(run_study(load_study(d / "s.yaml"), options(out)).complete);
  std::ofstream(d / "wrap.yaml") << "include: " << TOWSIM_CONFIG_DIR << "/prescribed.yaml\ntowfish: {mass_kg: 540}\n";
  const ExecReport r = run_study(load_study(d / "s.yaml"), options(out, true));
  CHECK(r.stale == std::vector<std::uint64_t>{0, 1});
  CHECK(r.skipped == 0);
}

TEST_CASE("truncated, empty and foreign case files are re-run by resume", "[study][resume][reliability]") {
  TempDir d("trunc");
  const StudyDef s = load_study(write_study(d, grid("50, 60")));
  const std::string out = d / "out.h5", ref = d / "ref.h5";
  REQUIRE(run_study(s, options(ref)).complete);
  REQUIRE(run_study(s, options(out)).complete);
  const std::string dir = case_dir(out);
  fs::resize_file(dir + "/case_00000001.h5", fs::file_size(dir + "/case_00000001.h5") / 2);
  fs::resize_file(dir + "/case_00000002.h5", 0);
  fs::copy_file(dir + "/case_00000000.h5", dir + "/case_00000003.h5", fs::copy_options::overwrite_existing);
  fs::remove(out);
  const ExecReport r = run_study(s, options(out, true));
  REQUIRE(r.complete);
  CHECK(r.invalid == std::vector<std::uint64_t>{1, 2, 3});
  CHECK(r.skipped == 1);
  require_same(ref, out);
}

TEST_CASE("a deleted case file is named by resume (the ledger recorded it), a never-run case is not", "[study][resume][reliability]") {
  TempDir d("lost");
  const StudyDef s = load_study(write_study(d, grid("50, 60")));
  const std::string out = d / "out.h5";
  REQUIRE(run_study(s, options(out)).complete);
  const std::string dir = case_dir(out);
  fs::remove(dir + "/case_00000002.h5");
  const ExecReport r = run_study(s, options(out, true));
  REQUIRE(r.complete);
  CHECK(r.lost == std::vector<std::uint64_t>{2});
  CHECK(r.ran == 1);
  // A fresh start (no ledger of case 2) runs it without calling it lost.
  fs::remove_all(dir);
  const ExecReport fresh = run_study(s, options(out, true));
  CHECK(fresh.lost.empty());
  CHECK(fresh.ran == 4);
  // The command line says which.
  fs::remove(dir + "/case_00000001.h5");
  const Child c = run_towsim({"study", s.file, "-q", "--resume", "-o", out}, d / "log");
  CHECK(c.code == 0);
  CHECK_THAT(c.log, Catch::Contains("1 finished case has no case file any more") && Catch::Contains("ran again: 1"));
}

TEST_CASE("a second writer of the same output fails at once, naming the holder", "[study][lock][reliability]") {
  TempDir d("lock");
  const std::string study = write_study(d, grid("50"));
  const std::string out = d / "out.h5";
  {
    const auto held = towsim::io::OutputLock::acquire(out, "the test");
    CHECK_THROWS_AS(towsim::io::OutputLock::acquire(out, "again"), towsim::io::LockError);
    CHECK_THROWS_WITH(run_study(load_study(study), options(out)),
                      Catch::Contains("pid " + std::to_string(getpid())) && Catch::Contains("the test"));
    const Child c = run_towsim({"study", study, "-q", "-o", out}, d / "log");
    CHECK(c.code == 8);
    CHECK_THAT(c.log, Catch::Contains("in use by another towsim (pid " + std::to_string(getpid())));
    CHECK(!fs::exists(case_dir(out)));  // refused before touching anything
  }
  CHECK(!fs::exists(towsim::io::OutputLock::lock_path(out)));  // let go: the lock file is gone
  // A holder killed with -9 leaves its lock file, but not its lock.
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const auto l = towsim::io::OutputLock::acquire(out, "child");
    pause();
    _exit(0);
  }
  while (!fs::exists(towsim::io::OutputLock::lock_path(out)) ||
         fs::file_size(towsim::io::OutputLock::lock_path(out)) == 0)
    usleep(1000);
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  CHECK(fs::exists(towsim::io::OutputLock::lock_path(out)));
  CHECK_NOTHROW(run_study(load_study(study), options(out)));
  // A lock file that cannot be created is an output that cannot be written (exit 6), not a lock another
  // towsim holds (exit 8): the folder is a file here.
  const std::string file = d / "not-a-folder";
  std::ofstream(file) << "x";
  CHECK_THROWS_AS(towsim::io::OutputLock::acquire(file + "/out.h5", "t"), towsim::io::WriteError);
  const Child w = run_towsim({"study", study, "-q", "-o", "/proc/towsim-out.h5"}, d / "log-proc");
  CHECK(w.code == 6);
  CHECK_THAT(w.log, Catch::Contains("output not written: cannot create the lock file"));
}

TEST_CASE("a full disk stops a study with exit 6 and --resume finishes it unchanged", "[study][disk][reliability]") {
  TempDir d("disk");
  const std::string study = write_study(d, grid("50, 60"));
  const std::string ref = d / "ref.h5";
  REQUIRE(run_study(load_study(study), options(ref)).complete);
  // File size limits from "no case file fits" to "the study file does not fit" (case files are ~13 kB).
  int failed_runs = 0;
  for (rlim_t limit : {1024, 8192, 20000, 40000, 60000}) {
    INFO("file size limit " << limit);
    const std::string out = d / ("out" + std::to_string(limit) + ".h5");
    const Child c = run_towsim({"study", study, "-q", "-j", "2", "-o", out}, d / "log", limit);
    INFO(c.log);
    REQUIRE(c.signal == 0);  // no crash
    REQUIRE((c.code == 6 || c.code == 0));
    if (c.code == 6) {
      ++failed_runs;
      CHECK_THAT(c.log, Catch::Contains("error: output not written") && Catch::Contains("File too large"));
      CHECK(!fs::exists(out));  // nothing unreadable at the final path
    }
    // Every case file present reads back whole.
    for (const auto& e : fs::directory_iterator(case_dir(out)))
      if (e.path().extension() == ".h5") CHECK_NOTHROW(towsim::io::H5File::open_read(e.path().string()));
    const Child again = run_towsim({"study", study, "-q", "--resume", "-o", out}, d / "log");
    INFO(again.log);
    REQUIRE(again.code == 0);
    require_same(ref, out);
  }
  CHECK(failed_runs == 5);
}

TEST_CASE("towsim run on a full disk: exit 6, one message, no file at the final path", "[cli][disk][reliability]") {
  TempDir d("rundisk");
  const std::string out = d / "run.h5";
  const Child c = run_towsim({"run", std::string(TOWSIM_CONFIG_DIR) + "/prescribed.yaml", "--set",
                              "simulation.duration_s=5", "-o", out},
                             d / "log", 16384);
  INFO(c.log);
  CHECK(c.signal == 0);
  CHECK(c.code == 6);
  CHECK_THAT(c.log, Catch::Contains("error: output not written") && Catch::Contains("File too large"));
  CHECK(!fs::exists(out));
  for (const auto& e : fs::directory_iterator(d.path)) CHECK(e.path().extension() != ".tmp");
  // With space, the same command writes a readable file.
  const Child ok = run_towsim({"run", std::string(TOWSIM_CONFIG_DIR) + "/prescribed.yaml", "--set",
                               "simulation.duration_s=5", "-o", out},
                              d / "log");
  CHECK(ok.code == 0);
  CHECK(towsim::io::H5File::open_read(out).read_doubles("/history/time").size() == 51);
}

TEST_CASE("a case beyond the run limits is recorded as an error, not run", "[study][limits][reliability]") {
  TempDir d("limits");
  const StudyDef s = load_study(write_study(d, "design: list\nfactors:\n  - {key: simulation.step_s, values: [0.05, 1e-9]}\n", "study.yaml", true));
  const ExecReport r = run_study(s, options(d / "out.h5"));
  REQUIRE(r.complete);
  CHECK(r.failed == 1);
  const auto f = towsim::io::H5File::open_read(d / "out.h5");
  const auto status = f.read_strings("/results/status"), reason = f.read_strings("/results/reason");
  CHECK(status == std::vector<std::string>{"ok", "error"});
  CHECK_THAT(reason[1], Catch::Contains("is too large: 2e+10 integration steps") && Catch::Contains("--allow-large"));
  // The study-level estimate finds it before anything runs.
  const CaseTable t = expand(s);
  const StudyEstimate e = estimate_study(s, t);
  CHECK(e.cases == 2);
  CHECK(e.worst_case == 1);
  CHECK_THROWS_AS(check_study_limits(e, {}, 1), towsim::config::LimitError);
}
