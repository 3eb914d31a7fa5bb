// Study-engine benchmark on the studies/envelope.yaml grid (1089 cases): the overhead per case (building
// its configuration and model, writing its case file, its share of the final assembly) against its
// simulation time (trim + integration), the peak memory after 100 and after all cases, and the parallel
// efficiency T1 / (2 T2) on 300 of the cases; then the parallel efficiency of the coupled default study
// (studies/default.yaml). Takes about 6 minutes; prints figures, asserts nothing.
#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "towsim/git_commit.hpp"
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
  const double sim_ms = 1e3 * (r.case_seconds + r.trim_seconds) / r.ran;
  const double over_ms = 1e3 * (r.setup_seconds + r.write_seconds + r.assemble_seconds) / r.ran;
  std::printf("%s: %zu cases in %.2f s wall; per case: simulation %.1f ms (trim %.2f ms), config + model %.2f ms, "
              "case file %.2f ms, assembly %.2f ms -> overhead %.2f %% of simulation; peak RSS %.1f MB\n",
              label, r.ran, r.wall_seconds, sim_ms, 1e3 * r.trim_seconds / r.ran, 1e3 * r.setup_seconds / r.ran,
              1e3 * r.write_seconds / r.ran, 1e3 * r.assemble_seconds / r.ran, 100.0 * over_ms / sim_ms, peak_mb());
}

// The first n rows of a grid study as a list study.
StudyDef first_rows(const StudyDef& full, std::size_t n) {
  StudyDef s = full;
  const CaseTable t = expand(full);
  s.design = "list";
  s.ties.clear();
  for (std::size_t c = 0; c < s.factors.size(); ++c) {
    s.factors[c].levels.clear();
    for (std::size_t r = 0; r < n; ++r) s.factors[c].levels.push_back(t.rows[r][c]);
  }
  return s;
}
}  // namespace

int main() {
  const std::string dir = (std::filesystem::temp_directory_path() / "towsim-bench-study").string();
  std::filesystem::create_directories(dir);
  StudyDef full = load_study(std::string(TOWSIM_SOURCE_DIR) + "/studies/envelope.yaml");
  std::printf("towsim %s (%s) study benchmark: %s, %zu cases\n", TOWSIM_VERSION, TOWSIM_GIT_COMMIT, full.name.c_str(),
              expand(full).rows.size());

  // Memory at 100 cases, then all cases (one process: the peak only grows).
  print("100 cases, 2 threads", run(first_rows(full, 100), 2, dir + "/small.h5"));
  print("all cases, 2 threads", run(full, 2, dir + "/all.h5"));
  // Parallel efficiency on the first 300 cases, 1 and 2 threads alternated three times, best of each
  // (this machine is shared: single runs vary by 10 % or more).
  const StudyDef part = first_rows(full, 300);
  double t1 = 1e300, t2 = 1e300;
  for (int rep = 0; rep < 3; ++rep) {
    t1 = std::min(t1, run(part, 1, dir + "/p1.h5").wall_seconds);
    t2 = std::min(t2, run(part, 2, dir + "/p2.h5").wall_seconds);
  }
  std::printf("300 cases: best of 3 on 1 thread %.2f s, on 2 threads %.2f s; parallel efficiency T1 / (2 T2) = %.3f\n",
              t1, t2, t1 / (2.0 * t2));

  // The built-in default study: the coupled system (tow vehicle, cable, towfish), issue 6's target.
  const StudyDef coupled = load_study(std::string(TOWSIM_SOURCE_DIR) + "/studies/default.yaml");
  double c1 = 1e300, c2 = 1e300;
  for (int rep = 0; rep < 3; ++rep) {
    c1 = std::min(c1, run(coupled, 1, dir + "/c1.h5").wall_seconds);
    c2 = std::min(c2, run(coupled, 2, dir + "/c2.h5").wall_seconds);
  }
  std::printf("%s (coupled, %zu cases): best of 3 on 1 thread %.2f s, on 2 threads %.2f s; parallel efficiency "
              "T1 / (2 T2) = %.3f; peak RSS of this process %.1f MB\n",
              coupled.name.c_str(), expand(coupled).rows.size(), c1, c2, c1 / (2.0 * c2), peak_mb());
  std::filesystem::remove_all(dir);
  return 0;
}
