// The time histories of a run: the channels recorded at every output time, each computed from a derivative
// evaluation at that time's state (one list of {name, unit, value}, so names and values cannot drift
// apart; the tow vehicle's channels exist only with a vehicle), and the cable's shape at the shape times.
//
// The output times within a step are recorded together. Their evaluations are independent (each a pure
// function of its time and state, in its own Scratch), so with threads > 1 they are shared out over OpenMP
// threads; the phase and turn columns follow the samples in time order. Every sample is computed from the
// same inputs on any thread, so the history is the same bit for bit whatever the thread count. Only for a
// run that is the whole job (towsim run -j), as the Jacobian's colours (coupling/newton_matrix.hpp).
#pragma once
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "towsim/coupling/scratch.hpp"
#include "towsim/model/model.hpp"
#include "towsim/run/events.hpp"
#include "towsim/run/run.hpp"

namespace towsim {

struct Sample;

/// One output time: the state there (by interpolation within the step) and its link drift.
struct OutputPoint {
  double t = 0.0, drift = 0.0;
  Eigen::VectorXd x;
};

class Recorder {
 public:
  /// Adds the channels of the model to h (empty columns). threads: OpenMP threads for the evaluations.
  Recorder(const Model& m, TimeHistory& h, int threads = 1);
  /// Records the first `count` points (in time order).
  void record(const std::vector<OutputPoint>& points, std::size_t count);
  /// Records the joints' positions at t.
  void shape(double t, const Eigen::VectorXd& x);

 private:
  const Model& m_;
  TimeHistory& h_;
  PhaseTracker phases_;
  std::vector<std::function<double(const Sample&)>> fn_;
  struct Work {
    explicit Work(const Model& m) : s(m), xdot(m.layout.size) {}
    Scratch s;
    Eigen::VectorXd xdot;
  };
  std::vector<Work> work_;  ///< one per thread
  std::vector<Phase> phase_;
  std::vector<int> turn_;
  void add(const std::string& n, const std::string& u, std::function<double(const Sample&)> f);
};

}  // namespace towsim
