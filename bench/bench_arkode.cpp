// SUNDIALS ARKODE against esdirk3 on the coupled default (issue 9: "use SUNDIALS if it serves, or write the
// scheme yourself if measurement shows it is faster"). ARKODE's ARKStep runs the same ESDIRK3(2)4L[2]SA
// table (ARKODE_ARK324L2SA_DIRK_4_2_3) on towsim's f, with towsim's Newton matrix as its linear solver (a
// matrix-embedded SUNLinearSolver that keeps its Jacobian and factorization by the policy of ARKODE's own
// matrix-based solvers, see ls_solve; each solve turns the kept Jacobian to the iterate's heading, as
// esdirk3 does per stage). So the two differ only in their step, predictor, Newton and Jacobian-reuse
// logic. Both stop at the schedule's breakpoints and apply the guidance's discrete changes between steps
// (ARKStepReset after each). ARKODE does not project the links back to their length; its largest link
// drift is printed. Built only when libsundials-dev is installed (not a CI dependency). Prints figures;
// asserts nothing.
#include <arkode/arkode_arkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "towsim/coupling/derivative.hpp"
#include "towsim/coupling/newton_matrix.hpp"
#include "towsim/coupling/scratch.hpp"
#include "towsim/run/breakpoints.hpp"
#include "towsim/run/events.hpp"

using namespace towsim;

namespace {

using Map = Eigen::Map<Eigen::VectorXd>;

struct Problem {
  explicit Problem(const Model& model) : m(model), s(model), nm(model), xdot(model.layout.size) {}
  const Model& m;
  Scratch s;
  NewtonMatrix nm;
  void* ark = nullptr;
  Eigen::VectorXd xdot;  ///< for the samples' evaluations
  long setups = 0, solves = 0, factorizations = 0, jacobian_evals = 0, jacobian_step = 0, conv_fails_seen = 0;
  bool valid = false;
  double gamma = -1.0;
};

Map view(N_Vector v) { return Map(N_VGetArrayPointer(v), N_VGetLength(v)); }

int rhs(realtype t, N_Vector y, N_Vector ydot, void* data) {
  auto* p = static_cast<Problem*>(data);
  Map out = view(ydot);
  calc_derivative(p->m, t, view(y), p->s, out);
  return out.allFinite() ? 0 : 1;  // recoverable: ARKODE retries with a smaller step
}

Problem* problem(SUNLinearSolver S) { return static_cast<Problem*>(S->content); }

SUNLinearSolver_Type ls_type(SUNLinearSolver) { return SUNLINEARSOLVER_MATRIX_EMBEDDED; }

// A matrix-embedded solver sets itself up inside its solves (ARKODE calls no setup for it). It follows the
// policy of ARKODE's own matrix-based solvers: a new Jacobian at the first solve, after a nonlinear
// convergence failure, and every 50 steps (msbj); a new factorization when gamma has moved by more than
// 20 % from the factored one (dgmax), the solve otherwise with the factored gamma (modified Newton).
int ls_solve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, realtype) {
  Problem* p = problem(S);
  realtype t = 0.0, gamma = 0.0;
  N_Vector zpred = nullptr, z = nullptr, Fi = nullptr, sdata = nullptr;
  void* user = nullptr;
  ARKStepGetNonlinearSystemData(p->ark, &t, &zpred, &z, &Fi, &gamma, &sdata, &user);
  long steps = 0, conv_fails = 0;
  ARKStepGetNumSteps(p->ark, &steps);
  ARKStepGetNumNonlinSolvConvFails(p->ark, &conv_fails);
  if (!p->valid || conv_fails > p->conv_fails_seen || steps >= p->jacobian_step + 50) {
    p->jacobian_evals += p->nm.evaluate(t, view(z), p->s);
    ++p->setups;
    p->valid = true;
    p->gamma = -1.0;
    p->jacobian_step = steps;
    p->conv_fails_seen = conv_fails;
  }
  if (p->gamma <= 0.0 || std::abs(gamma / p->gamma - 1.0) > 0.2) {
    ++p->factorizations;
    if (!p->nm.factor(gamma)) {
      p->valid = false;
      return 1;  // recoverable
    }
    p->gamma = gamma;
  }
  p->nm.turn_to(t, view(z));
  Map out = view(x);
  out = view(b);
  p->nm.solve(out);
  ++p->solves;
  return 0;
}

struct Outcome {
  bool ok = false;
  std::string why;
  double wall = 0.0, peak_tension = 0.0, peak_depth = -std::numeric_limits<double>::infinity(), drift = 0.0;
  long steps = 0, rhs = 0, setups = 0, factorizations = 0, jacobian_evals = 0, solves = 0, error_fails = 0, conv_fails = 0, iterations = 0;
};

// One ARKODE run of the model from its trim, sampled at the model's output times for the peaks.
Outcome run_arkode(const Model& m, double rtol, double atol, bool tuned) {
  Outcome o;
  const Eigen::VectorXd x0 = initial_state(m);
  const int n = m.layout.size;
  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  Problem p(m);
  N_Vector y = N_VNew_Serial(n, ctx), yout = N_VNew_Serial(n, ctx);
  view(y) = x0;
  SUNLinearSolver LS = SUNLinSolNewEmpty(ctx);
  LS->content = &p;
  LS->ops->gettype = ls_type;
  LS->ops->solve = ls_solve;
  const auto wall0 = std::chrono::steady_clock::now();
  p.ark = ARKStepCreate(nullptr, rhs, 0.0, y, ctx);
  ARKStepSetUserData(p.ark, &p);
  ARKStepSetTableNum(p.ark, ARKODE_ARK324L2SA_DIRK_4_2_3, ARKODE_ERK_NONE);
  ARKStepSStolerances(p.ark, rtol, atol);
  ARKStepSetLinearSolver(p.ark, LS, nullptr);
  ARKStepSetMaxStep(p.ark, m.sim.max_step);
  ARKStepSetMaxNumSteps(p.ark, 1000000);
  if (tuned) {  // esdirk3's 10 Newton iterations a stage where ARKODE allows 3; its variable-order predictor
    ARKStepSetMaxNonlinIters(p.ark, 10);
    ARKStepSetPredictorMethod(p.ark, 2);
  }
  StepObserver observer(m, 0.0, x0);
  const std::vector<double> breaks = schedule_breakpoints(m);
  std::size_t k_break = 0;
  const double T = m.sim.duration, dt_out = 1.0 / m.sim.output_rate;
  long k_out = 0;
  double t = 0.0;
  auto sample = [&](double ts, const Eigen::Ref<const Eigen::VectorXd>& xs) {
    calc_derivative(m, ts, xs, p.s, p.xdot);
    o.peak_tension = std::max(o.peak_tension, p.s.tow_force_n.norm());
    o.peak_depth = std::max(o.peak_depth, p.s.bottom.pose.r_o.z());
    o.drift = std::max(o.drift, link_drift(m, ts, xs));
  };
  while (t < T - 1e-9) {
    while (k_break < breaks.size() && breaks[k_break] <= t + 1e-9) ++k_break;
    const double stop = k_break < breaks.size() ? std::min(breaks[k_break], T) : T;
    ARKStepSetStopTime(p.ark, stop);
    double t_new = t;
    const int flag = ARKStepEvolve(p.ark, stop, y, &t_new, ARK_ONE_STEP);
    if (flag < 0) {
      o.why = "ARKStepEvolve failed with flag " + std::to_string(flag) + " at t = " + std::to_string(t);
      break;
    }
    for (; k_out * dt_out <= t_new + 1e-9; ++k_out) {
      ARKStepGetDky(p.ark, std::min(k_out * dt_out, t_new), 0, yout);
      sample(k_out * dt_out, view(yout));
    }
    Eigen::VectorXd xs = view(y);
    const bool switched = observer.after_step(t_new, xs);
    if (switched || t_new >= stop - 1e-9) {
      view(y) = xs;
      ARKStepReset(p.ark, t_new, y);
    }
    t = t_new;
  }
  o.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  o.ok = o.why.empty();
  ARKStepGetNumSteps(p.ark, &o.steps);
  long fe = 0;
  ARKStepGetNumRhsEvals(p.ark, &fe, &o.rhs);
  ARKStepGetNumErrTestFails(p.ark, &o.error_fails);
  ARKStepGetNumNonlinSolvConvFails(p.ark, &o.conv_fails);
  ARKStepGetNumNonlinSolvIters(p.ark, &o.iterations);
  o.setups = p.setups;
  o.jacobian_evals = p.jacobian_evals;
  o.factorizations = p.factorizations;
  o.solves = p.solves;
  ARKStepFree(&p.ark);
  SUNLinSolFreeEmpty(LS);
  N_VDestroy(y);
  N_VDestroy(yout);
  SUNContext_Free(&ctx);
  return o;
}

double peak(const RunResult& r, const char* n) {
  const auto& c = bench::col(r, n);
  return *std::max_element(c.begin(), c.end());
}

}  // namespace

int main() {
  std::printf("towsim %s: SUNDIALS ARKODE (ARKStep, the same ESDIRK3(2)4L[2]SA table, towsim's Newton matrix "
              "as its linear solver) against esdirk3, one core\n", TOWSIM_VERSION);
  const Model ref_m = bench::load("default.yaml", {"simulation.relative_tolerance=1e-8", "simulation.absolute_tolerance=1e-8"});
  const RunResult ref = run_simulation(ref_m, initial_state(ref_m));
  const double Tr = peak(ref, "tension_top"), zr = peak(ref, "depth");
  std::printf("(b) coupled default, 300 s; reference esdirk3 at 1e-8: peak T %.2f N, peak depth %.3f m\n", Tr, zr);
  for (const auto& [rtol, atol] : std::vector<std::pair<double, double>>{{1e-4, 1e-6}, {1e-5, 1e-6}, {1e-6, 1e-6}}) {
    const Model m = bench::load("default.yaml", {"simulation.relative_tolerance=" + std::to_string(rtol),
                                                 "simulation.absolute_tolerance=" + std::to_string(atol)});
    const RunResult mine = bench::best_of(m, 3);
    std::printf("  rtol %.0e atol %.0e\n    %-34s %7.0fx real time (%.3f s) steps %5ld rej %3ld evals %6ld jac %4ld lu %4ld"
                " | peak T %+.4f %% peak depth %+.4f %%\n",
                rtol, atol, (std::string("esdirk3 ") + mine.status.name()).c_str(), m.sim.duration / mine.wall_seconds, mine.wall_seconds, mine.stats.accepted,
                mine.stats.rejected, mine.evaluations, mine.stats.jacobians, mine.stats.factorizations,
                100.0 * (peak(mine, "tension_top") - Tr) / Tr, 100.0 * (peak(mine, "depth") - zr) / zr);
    for (const bool tuned : {false, true}) {
      Outcome best;
      for (int i = 0; i < 3; ++i) {
        Outcome o = run_arkode(m, rtol, atol, tuned);
        if (i == 0 || o.wall < best.wall) best = o;
      }
      const char* what = tuned ? "ARKODE, 10 iterations, predictor 2" : "ARKODE, its defaults";
      if (!best.ok) {
        std::printf("    %-34s failed: %s\n", what, best.why.c_str());
        continue;
      }
      std::printf("    %-34s %7.0fx real time (%.3f s) steps %5ld err-fail %3ld conv-fail %3ld f evals %6ld (+ %ld in %ld "
                  "Jacobians) Newton iterations %6ld lu %4ld solves %6ld | peak T %+.4f %% peak depth %+.4f %% link drift %.1e\n",
                  what, m.sim.duration / best.wall, best.wall, best.steps, best.error_fails, best.conv_fails, best.rhs,
                  best.jacobian_evals, best.setups, best.iterations, best.factorizations, best.solves,
                  100.0 * (best.peak_tension - Tr) / Tr, 100.0 * (best.peak_depth - zr) / zr, best.drift);
    }
  }
}
