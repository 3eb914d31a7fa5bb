// What an integrator sees of a system: a state size, a derivative, an optional projection after each
// accepted step, and optional linear solves with (I - gh J) for the (linearly) implicit methods.
// Integrators know nothing else of the physics.
#pragma once
#include <Eigen/Core>
#include <complex>

namespace towsim {

class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int size() const = 0;
  virtual void derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot) = 0;
  virtual void project(double /*t*/, Eigen::Ref<Eigen::VectorXd> /*x*/) {}
  /// For linearly implicit methods: prepare (I - gh J~) at (t, x) for an approximation J~ of the
  /// Jacobian that the system chooses, then solve with it in place. Systems without one use J~ = 0.
  virtual void prepare_solve(double, const Eigen::Ref<const Eigen::VectorXd>&, double) {}
  virtual void solve(Eigen::Ref<Eigen::VectorXd>) {}
  /// For implicit methods with Newton iterations (Esdirk32): keep the Jacobian J = df/dx at (t, x), factor
  /// (I - gh J) with the kept J, and solve with the factors in place. J only steers the Newton iterations,
  /// so an old one costs iterations, never accuracy. Systems without them cannot be integrated so.
  virtual bool has_newton() const { return false; }
  virtual void newton_jacobian(double /*t*/, const Eigen::Ref<const Eigen::VectorXd>& /*x*/) {}
  virtual bool newton_factor(double /*gh*/) { return false; }
  virtual void newton_solve(Eigen::Ref<Eigen::VectorXd> /*rhs*/) {}
  /// The predictor (t, x) of the stage that the coming solves serve: a system may adapt its kept J to it
  /// (an exact symmetry of its equations), without a new factorization.
  virtual void newton_at(double /*t*/, const Eigen::Ref<const Eigen::VectorXd>& /*x*/) {}
  /// The size m_i against which a relative tolerance measures component i of x (Esdirk32's error weights
  /// 1 / (atol + rtol m_i)): |x_i|, unless the system knows a component's own scale.
  virtual void magnitudes(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> m) const {
    m = x.cwiseAbs();
  }
  /// The sizes against which the Newton iterations' corrections are measured (their convergence test, with
  /// the same tolerances): the error test's magnitudes unless the system knows better.
  virtual void newton_magnitudes(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> m) const {
    magnitudes(x, m);
  }
  long evaluations = 0;
};

/// ROS2, the two-stage second-order L-stable Rosenbrock W-method of Verwer, Spee, Blom & Hundsdorfer
/// (SIAM J. Sci. Comput. 20, 1999), gamma = 1 + 1/sqrt(2). Second order for any J~, so the system may
/// offer only the stiff part of its Jacobian:
///   (I - gamma h J~) k1 = f(t, x),  (I - gamma h J~) k2 = f(t + h, x + h k1) - 2 k1,
///   x_new = x + 3/2 h k1 + 1/2 h k2.
/// With J~ = 0 it is Heun's method. Two evaluations per step when the caller passes f(t, x). Because the
/// order holds for any J~, the prepared solve may be kept for `refresh` steps of the same size (a frozen
/// W-matrix); it is rebuilt when h changes.
class Ros2 {
 public:
  Ros2(int n, int refresh = 1) : refresh_(refresh < 1 ? 1 : refresh), k1_(n), k2_(n), tmp_(n) {}
  void step(OdeSystem& sys, double t, Eigen::Ref<Eigen::VectorXd> x, double h, const Eigen::VectorXd& f0);

 private:
  int refresh_, age_ = 0;
  double h_prepared_ = -1.0;
  Eigen::VectorXd k1_, k2_, tmp_;
};

/// Classic fixed-step fourth-order Runge-Kutta. Workspace is allocated once. The caller passes
/// f(t, x), which it usually has from the previous step's end (dense output needs it anyway).
class Rk4 {
 public:
  explicit Rk4(int n) : k2_(n), k3_(n), k4_(n), tmp_(n) {}
  void step(OdeSystem& sys, double t, Eigen::Ref<Eigen::VectorXd> x, double h, const Eigen::VectorXd& k1);

 private:
  Eigen::VectorXd k2_, k3_, k4_, tmp_;
};

/// Cubic Hermite interpolation on [t0, t0 + h] from both ends' states and derivatives, theta in [0, 1]
/// (third-order dense output for any one-step method).
void hermite(const Eigen::VectorXd& x0, const Eigen::VectorXd& f0, const Eigen::VectorXd& x1,
             const Eigen::VectorXd& f1, double h, double theta, Eigen::VectorXd& out);

/// Dormand-Prince 5(4) embedded pair with FSAL and a PI step-size controller (Hairer, Norsett & Wanner,
/// Solving ODEs I, II.4). Error norm: RMS of err_i / (atol + rtol max(|x_i|, |x_new_i|)).
class Dopri5 {
 public:
  Dopri5(int n, double rtol, double atol);
  /// Attempts one step of size h from (t, x). On acceptance x is advanced and true returned; h_next is the
  /// proposed next step either way.
  bool try_step(OdeSystem& sys, double t, Eigen::Ref<Eigen::VectorXd> x, double h, double& h_next);
  double last_error() const { return err_; }
  /// f at the end of the last accepted step (first-same-as-last).
  const Eigen::VectorXd& end_derivative() const { return k1_; }
  void reset() { fsal_valid_ = false; }

 private:
  double rtol_, atol_, err_ = 0.0, err_prev_ = 1e-4;
  bool fsal_valid_ = false;
  Eigen::VectorXd k1_, k2_, k3_, k4_, k5_, k6_, k7_, tmp_, xnew_;
};

/// What an error-controlled integrator did in one run.
struct StepStats {
  long accepted = 0, rejected = 0;  ///< steps; rejected: by the error test or after a Newton failure
  long newton_failures = 0;         ///< Newton iterations that did not converge (each is a retry)
  long newton_iterations = 0, jacobians = 0, factorizations = 0;
  double min_step = 0.0, max_step = 0.0;  ///< smallest and largest accepted step [s] (0 before the first)
  void accept(double h);
};

/// ESDIRK3(2)4L[2]SA, the implicit part of Kennedy & Carpenter's ARK3(2)4L[2]SA (Appl. Numer. Math. 44,
/// 2003): four stages, the first explicit (f at the step's start), three implicit with the same diagonal
/// gamma = 0.4358665..., L-stable, stiffly accurate (the last stage is the solution), third order with an
/// embedded second-order solution for error control. Each implicit stage is solved by a simplified Newton
/// iteration with (I - gamma h J) from the system, the first implicit stage started from the cubic through
/// the last step's ends, the later two from this step's earlier slopes (x plus the integral of the line or
/// parabola through them: an interpolation, where the cubic extrapolated; 12 % fewer evaluations in the
/// coupled default, 16 % in the trials' figure 8); J is re-evaluated only when the iterations slow down or
/// fail (then also at the next 4 steps' starts), and the system is told each stage's predictor so that it
/// can carry a kept J along an exact symmetry; up to 10 iterations a stage, each stage's iterations
/// stopped when their estimated error is below min(0.03, sqrt(rtol)) of the tolerance, measured in the
/// system's Newton magnitudes (OdeSystem::newton_magnitudes; Hairer & Wanner's choice in RADAU5; 0.01 at
/// the default rtol 1e-4), and the matrix refactored only when gamma h changes (the step is kept when the
/// controller would change it by less than 20 %). A Newton failure with a fresh J halves the step and
/// holds later steps below 3/4 of the failed one, a bound that grows 2 % per accepted step (a kink in f,
/// such as an actuator's rate limit, makes a large step fail again and again otherwise). Error: RMS of
/// err_i / (atol + rtol max(m_i(x), m_i(x_new))) with the system's magnitudes m (OdeSystem::magnitudes;
/// |x_i| by default), the embedded difference filtered by (I - gamma h J)^-1 (Hairer & Wanner II, IV.8)
/// so that stiff components do not reject steps they damp.
class Esdirk32 {
 public:
  Esdirk32(int n, double rtol, double atol);
  /// Attempts one step of size h from (t, x), given f0 = f(t, x). On acceptance x is advanced (and
  /// projected) and true returned; h_next is the proposed next step either way.
  bool try_step(OdeSystem& sys, double t, Eigen::Ref<Eigen::VectorXd> x, double h, const Eigen::VectorXd& f0,
                double& h_next);
  /// A first step from the size of x, f0 and f's change over an Euler step (Hairer, Norsett & Wanner I,
  /// II.4), at most h_max.
  double initial_step(OdeSystem& sys, double t, const Eigen::VectorXd& x, const Eigen::VectorXd& f0, double h_max);
  const StepStats& stats() const { return stats_; }
  /// f jumped at the step's end (a discrete change of the system, a waypoint switch): the last step's
  /// cubic no longer predicts the next stages.
  void restart() { prev_valid_ = false; }
  /// The method's stability function: a step's amplification of y' = lambda y, z = h lambda.
  static std::complex<double> amplification(std::complex<double> z);
  /// The largest step up to h_max whose amplification of an unstable mode exp(lambda t) (Re lambda > 0)
  /// is its growth over the step within 10 %: |ln|R(h lambda)| - h Re lambda| <= 0.1 h Re lambda. An
  /// L-stable method damps unstable modes too once |h lambda| is large.
  static double resolving_step(std::complex<double> lambda, double h_max);

 private:
  double rtol_, atol_, newton_tol_, eta_ = 1.0, gh_factored_ = -1.0;
  bool jac_valid_ = false, jac_fresh_ = false, jac_stale_ = false, prev_valid_ = false;
  int fresh_steps_ = 0;  ///< steps still to start with a new Jacobian
  StepStats stats_;
  double h_prev_ = 0.0, h_cap_ = 0.0;  ///< h_cap_: steps held below a size Newton failed at (grows 2 % a step)
  double t_cap_ = 0.0;                 ///< end of the failed step: past it, h_cap_ grows 50 % a step
  Eigen::VectorXd k_[4], base_, z_, fz_, del_, w_, wn_, err_, x_prev_, f_prev_, mag_, mag_new_, newton_mag_;
  void set_weights(const OdeSystem& sys, const Eigen::VectorXd& x);  ///< w_, wn_ from x's magnitudes, into mag_
  void predict(const Eigen::Ref<const Eigen::VectorXd>& x, double h, int i);  ///< z_: stage i's first iterate
  bool newton(OdeSystem& sys, double t, double gh);
  static double wnorm(const Eigen::VectorXd& v, const Eigen::VectorXd& w);
};

}  // namespace towsim
