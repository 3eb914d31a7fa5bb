// Linear stability of a state of the coupled equations (the trimmed initial state of a run): the
// eigenvalues of J = df/dx with the largest real parts, from the Newton matrix that esdirk3 uses.
//
// Cayley transform. With M = I - c J (c > 0), C = M^-1 (I + c J) = 2 M^-1 - I has the eigenvalues
// mu = (1 + c lambda) / (1 - c lambda) for the eigenvalues lambda of J, and |mu| > 1 exactly when
// Re lambda > 0: the unstable modes are C's dominant ones, whatever the fast stable modes (cable waves at
// hundreds of rad/s map next to mu = -1, inside the unit circle). Arnoldi's method on C (only band solves
// with the factored Newton matrix; no product with J) finds them; each Ritz value is mapped back by
// lambda = (mu - 1) / (c (mu + 1)) and kept when its residual says it has converged.
//
// Why it matters: an L-stable method damps an unstable mode too when its growth rate times the step is
// large, so esdirk3 at steps of seconds flew a towfish whose straight tow is unstable in roll as a calm one
// (docs/implicit.md, "Saturated actuators"). A run therefore checks its initial state, reports its
// unstable modes, and bounds error-controlled steps so that the growth is resolved.
#pragma once
#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

#include "towsim/integrate/ode.hpp"
#include "towsim/model/model.hpp"

namespace towsim {

struct Mode {
  std::complex<double> lambda;  ///< eigenvalue of J [1/s]
  std::string component;        ///< the part of the model with the largest share of the mode's shape
  double period() const;        ///< 2 pi / |Im lambda| [s], infinity for a real eigenvalue
  std::string text() const;     ///< "towfish actuator fin_top: growth rate 0.76 1/s (doubles in 0.91 s), period 0.68 s"
};

struct StabilityReport {
  bool computed = false;      ///< false when not asked for (no body), or without a Newton matrix to use
  std::string note;           ///< why it was not computed
  std::vector<Mode> unstable;  ///< converged modes with Re lambda above the threshold, most unstable first
  std::string text() const;   ///< one line per unstable mode, or "stable"
  /// The largest growth rate [1/s]: 0 when no mode grows, NaN when not computed.
  double growth_rate() const;
  /// esdirk3's largest step, at most h_max, that resolves the growth of every unstable mode
  /// (Esdirk32::resolving_step); h_max when none grows.
  double step_bound(double h_max) const;
};

struct StabilityOptions {
  double scale = 0.1;          ///< c of the Cayley transform [s]: modes with |lambda| near 1/c separate best
  int krylov = 40;             ///< Arnoldi vectors
  double threshold = 0.01;     ///< Re lambda [1/s] below which a mode is not reported (e-folding in 100 s)
  double tolerance = 1e-3;     ///< Ritz residual, relative to |mu|, for a Ritz value to count as converged
  double dynamics_tolerance = 0.05;  ///< |J v - lambda v| / (|lambda| |v|) of the equations, for a mode to count
};

/// Whether a run analyses its initial state: only with a body (a tow vehicle or a towfish), whose control
/// loops are what has been found to grow; a cable between point ends is not analysed (a long bare cable
/// under RK4 would build a Newton matrix just for this).
bool stability_applies(const Model& model);

/// The modes of J at (t, x) with the largest real parts; not computed (with the reason in the note) where
/// stability_applies is false.
StabilityReport linear_stability(const Model& model, double t, const Eigen::VectorXd& x,
                                 const StabilityOptions& options = {});

}  // namespace towsim
