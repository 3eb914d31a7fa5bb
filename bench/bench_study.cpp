// Study-engine benchmark: the studies/envelope.yaml grid (1089 cases) on 1 and 2 threads; prints the
// parallel efficiency T1 / (2 T2), the overhead per case (configuration loading and trim, case-file
// writing, final assembly) against its integration time, and the peak memory after 100 and after all
// cases. Takes a few minutes; prints figures, asserts nothing.
#include <sys/resource.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "towsim/study/executor.hpp"

using namespace towsim::study;

namespace {
double peak_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss / 1024.0;
}

ExecReport run(StudyDef s, int jobs, const std::string& out) {
  ExecOptions o;
  o.output = out;
  o.jobs = jobs;
  o.progress = false;
  return run_study(s, o);
}

void print(const char* label, const ExecReport& r) {
  const double per_case_ms = 1e3 * r.case_seconds / r.ran;
  const double over_ms = 1e3 * (r.setup_seconds + r.write_seconds + r.assemble_seconds) / r.ran;
  std::printf("%s: %zu cases in %.2f s wall; per case: integration %.1f ms, setup (config + trim) %.2f ms, "
              "case file %.2f ms, assembly %.2f ms -> overhead %.2f %% of integration; peak RSS %.1f MB\n",
              label, r.ran, r.wall_seconds, per_case_ms, 1e3 * r.setup_seconds / r.ran, 1e3 * r.write_seconds / r.ran,
              1e3 * r.assemble_seconds / r.ran, 100.0 * over_ms / per_case_ms, peak_mb());
}
}  // namespace

int main() {
  const std::string dir = (std::filesystem::temp_directory_path() / "towsim-bench-study").string();
  std::filesystem::create_directories(dir);
  StudyDef full = load_study(std::string(TOWSIM_SOURCE_DIR) + "/studies/envelope.yaml");
  std::printf("towsim %s (%s) study benchmark: %s, %zu cases\n", TOWSIM_VERSION, TOWSIM_GIT_COMMIT, full.name.c_str(),
              expand(full).rows.size());

  // Memory at 100 cases: the first 100 of the grid, as a list study of the same rows.
  StudyDef small = full;
  small.design = "list";
  const CaseTable t = expand(full);
  small.ties.clear();
  for (std::size_t c = 0; c < small.factors.size(); ++c) {
    small.factors[c].levels.clear();
    for (std::size_t r = 0; r < 100; ++r) small.factors[c].levels.push_back(t.rows[r][c]);
  }
  print("100 cases, 2 threads", run(small, 2, dir + "/small.h5"));
  const ExecReport r2 = run(full, 2, dir + "/j2.h5");
  print("all cases, 2 threads", r2);
  const ExecReport r1 = run(full, 1, dir + "/j1.h5");
  print("all cases, 1 thread ", r1);
  std::printf("parallel efficiency T1 / (2 T2) = %.3f\n", r1.wall_seconds / (2.0 * r2.wall_seconds));
  std::filesystem::remove_all(dir);
  return 0;
}
