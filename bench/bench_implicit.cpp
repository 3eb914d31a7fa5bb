// The implicit error-controlled integrator (esdirk3) against tight-tolerance references, issue 9:
//   (a) the 1000 m bare cable of the steady-tow oracle with its 0.736 m sphere, 100 and 200 links, towed at
//       6 kn through one full 589 m diameter circle and then straight, 2400 s (configs/bench/turn-1000m.yaml);
//   (b) the coupled default (configs/default.yaml: tow vehicle, 250 m / 50 links, towfish, 300 s);
// each at the default tolerance and at tighter ones: real-time factor (one core), step statistics, peak
// top tension, peak depth and the RMS of the depth history against the reference (esdirk3 at
// rtol = atol = 1e-8), with RK4 at a step it is clean at for comparison, and the default tolerance on two
// threads (the recorder beside the steps, run/recorder.hpp; the speed-up and whether the results are
// identical); (s) a sweep of (a) over tow speed
// and turn diameter. `bench_implicit [aAbs]` runs some of them. Prints figures; asserts nothing.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "towsim/git_commit.hpp"

using namespace towsim;
using towsim::bench::best_of;
using towsim::bench::col;
using towsim::bench::load;
using towsim::bench::speed_figure;

namespace {

double peak(const RunResult& r, const char* n) {
  const auto& c = col(r, n);
  return *std::max_element(c.begin(), c.end());
}

void report(const char* what, const Model& m, const RunResult& r, const RunResult& ref) {
  const double T = peak(r, "tension_top"), Tr = peak(ref, "tension_top");
  const double z = peak(r, "depth"), zr = peak(ref, "depth");
  const auto &d = col(r, "depth"), &dr = col(ref, "depth");
  double ss = 0.0;
  const std::size_t n = std::min(d.size(), dr.size());
  for (std::size_t i = 0; i < n; ++i) ss += (d[i] - dr[i]) * (d[i] - dr[i]);
  const StepStats& s = r.stats;
  std::printf("  %-26s %-8s %20s (%.3f s) evals %6ld steps %5ld rej %3ld newton-fail %3ld jac %4ld lu %5ld h %.3g..%.3g | "
              "peak T %.2f N (%+.4f %%) peak depth %.3f m (%+.4f %%) rms depth %.2e m\n",
              what, r.status.name(), speed_figure(r, m).c_str(), r.wall_seconds, r.evaluations, s.accepted, s.rejected,
              s.newton_failures, s.jacobians, s.factorizations, s.min_step, s.max_step, T, 100.0 * (T - Tr) / Tr, z,
              100.0 * (z - zr) / zr, std::sqrt(ss / std::max<std::size_t>(n, 1)));
}

void case_study(const char* title, const std::string& cfg, std::vector<std::string> base, const char* rk4_step) {
  std::printf("%s\n", title);
  auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> s = base;
    s.insert(s.end(), more.begin(), more.end());
    return load(cfg, s);
  };
  const Model ref_m = with({"simulation.integrator=esdirk3", "simulation.relative_tolerance=1e-8",
                            "simulation.absolute_tolerance=1e-8"});
  const RunResult ref = run_simulation(ref_m, initial_state(ref_m));
  report("reference esdirk3 1e-8", ref_m, ref, ref);
  const Model rk = with({"simulation.integrator=rk4", std::string("simulation.step_s=") + rk4_step});
  report((std::string("rk4 h = ") + rk4_step + " s").c_str(), rk, best_of(rk, 1), ref);
  for (const char* tol : {"default", "1e-5", "1e-6"}) {
    std::vector<std::string> s = {"simulation.integrator=esdirk3"};
    if (std::string(tol) != "default") {
      s.push_back(std::string("simulation.relative_tolerance=") + tol);
      s.push_back(std::string("simulation.absolute_tolerance=") + tol);
    }
    const Model m = with(s);
    const RunResult one = best_of(m, 3);
    report((std::string("esdirk3 tol ") + (std::string(tol) == "default" ? "default 1e-4/1e-6" : tol)).c_str(), m,
           one, ref);
    if (std::string(tol) != "default") continue;
    // The same run on two threads (the recorder's samples beside the steps): the same answers, bit for bit.
    const RunResult two = best_of(m, 3, 2);
    report("esdirk3 default, 2 threads", m, two, ref);
    bool same = one.history.columns == two.history.columns && one.final_state == two.final_state;
    std::printf("  2 threads / 1 thread: %.2fx faster, results %s\n", one.wall_seconds / two.wall_seconds,
                same ? "identical bit for bit" : "DIFFERENT");
  }
}

// The turn case over tow speeds 2 to 12 kn and turn diameters 0.3, 1 and 3 times the 1000 m scope, at the
// default tolerances: whether each run completes, and at what cost.
void sweep() {
  std::printf("(s) sweep of the 100-link turn at the default tolerances: speed x turn diameter\n");
  int failed = 0;
  for (double kn : {2.0, 4.0, 6.0, 8.0, 10.0, 12.0})
    for (double dia : {300.0, 1000.0, 3000.0}) {
      const Model m = load("bench/turn-1000m.yaml", {"tow_point.speed_m_s=" + std::to_string(kn * 1852.0 / 3600.0),
                                                     "tow_point.turn.diameter_m=" + std::to_string(dia)});
      const RunResult r = run_simulation(m, initial_state(m));
      failed += r.status.code != RunStatus::Code::ok;
      std::printf("  %4.0f kn %5.0f m: %-8s %20s steps %4ld rej %3ld newton-fail %3ld h %.3g..%.3g peak T %8.1f N "
                  "peak depth %6.1f m %s\n",
                  kn, dia, r.status.name(), speed_figure(r, m).c_str(), r.stats.accepted, r.stats.rejected,
                  r.stats.newton_failures, r.stats.min_step, r.stats.max_step, peak(r, "tension_top"), peak(r, "depth"),
                  r.status.code == RunStatus::Code::ok ? "" : r.status.str().c_str());
    }
  std::printf("  %d of 18 runs did not complete\n", failed);
}

}  // namespace

int main(int argc, char** argv) {
  // An optional argument picks the cases to run: any of the letters a (100 links), A (200 links), b, s.
  const std::string pick = argc > 1 ? argv[1] : "aAbs";
  std::printf("towsim %s (%s) implicit-integrator benchmark, one core unless a line says 2 threads\n", TOWSIM_VERSION, TOWSIM_GIT_COMMIT);
  if (pick.find('a') != std::string::npos) case_study("(a) 1000 m bare cable, 100 links, 6 kn, 589 m circle, 2400 s", "bench/turn-1000m.yaml", {}, "0.05");
  if (pick.find('A') != std::string::npos) case_study("(a) the same, 200 links", "bench/turn-1000m.yaml", {"cable.links=200"}, "0.025");
  if (pick.find('b') != std::string::npos) case_study("(b) coupled default: tow vehicle + 250 m / 50 links + towfish, 300 s", "default.yaml", {}, "0.05");
  if (pick.find('s') != std::string::npos) sweep();
  return 0;
}
