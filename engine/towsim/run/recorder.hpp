// The time histories of a run: the channels recorded at every output time, each computed from a derivative
// evaluation at that time's state (one list of {name, unit, value}, so names and values cannot drift
// apart; the tow vehicle's channels exist only with a vehicle), and the cable's shape at the shape times.
//
// The output times within a step are recorded together. With a shared loop of two members or more they
// are computed on a thread of the recorder's own while the run goes on with its next steps: the run hands
// over each step's ends and output times, and the recorder's thread interpolates and evaluates them in
// time order, so the phase and turn columns follow as before. Between two samples, and while it waits for
// points, that thread takes part in the loop's work (member 1: the Jacobian's colours,
// coupling/newton_matrix.hpp), so that two threads keep two cores busy. Every sample is the same pure
// function of its time and state, in the recorder's own Scratch, so the history is the same bit for bit
// whatever the thread count. Only for a run that is the whole job (towsim run -j). finish() waits for the
// last points; the history is complete only after it.
#pragma once
#include <Eigen/Core>
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "towsim/coupling/scratch.hpp"
#include "towsim/model/model.hpp"
#include "towsim/parallel/shared_loop.hpp"
#include "towsim/run/events.hpp"
#include "towsim/run/run.hpp"

namespace towsim {

struct Sample;

/// One step [t, t + h] and the output times within it: the step's ends (states and derivatives), between
/// which the recorder interpolates the state at each time (cubic Hermite). The caller's vectors are only
/// read; with a thread of its own, the recorder copies them for later.
struct OutputSpan {
  double t = 0.0, h = 0.0;
  const Eigen::VectorXd &x0, &f0, &x1, &f1;
  const std::vector<double>& times;
};

class Recorder {
 public:
  /// Adds the channels of the model to h (empty columns). A loop of two members or more: the samples are
  /// computed on a thread of their own, beside the run, which is the loop's member 1 (it outlives this).
  Recorder(const Model& m, TimeHistory& h, SharedLoop* loop = nullptr);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;
  /// Records the output times of a step (in time order, after those recorded before): the state at each
  /// by Hermite interpolation between the step's ends, its link drift, and the channels.
  void record(const OutputSpan& span);
  /// Records the joints' positions at t.
  void shape(double t, const Eigen::VectorXd& x);
  /// Waits until every point handed over is recorded; rethrows what an evaluation on the recorder's thread
  /// threw. The history is complete after it.
  void finish();

 private:
  const Model& m_;
  TimeHistory& h_;
  PhaseTracker phases_;
  std::vector<std::function<double(const Sample&)>> fn_;
  Scratch s_;
  Eigen::VectorXd xdot_;
  void add(const std::string& n, const std::string& u, std::function<double(const Sample&)> f);
  Eigen::VectorXd x_;  ///< the interpolated state of the sample being computed
  void compute(const OutputSpan& span, bool assist = false);
  SharedLoop* loop_ = nullptr;

  // The recorder's thread (threads > 1): copies of the steps' spans in time order, spare ones for reuse.
  struct Copy {
    double t = 0.0, h = 0.0;
    Eigen::VectorXd x0, f0, x1, f1;
    std::vector<double> times;
    OutputSpan span() const { return {t, h, x0, f0, x1, f1, times}; }
  };
  /// Steps' spans waiting at most (then the run waits). The recorder is the slower thread in steady tow
  /// (steps of seconds, tens of samples each) and the steps' thread in transients, so the queue carries
  /// the samples of the steady stretches into the transients: 16 spans held the coupled default's two
  /// threads to 1.33x one thread, 256 give 1.47x. 4 n doubles a span (11 kB for the coupled default).
  static constexpr std::size_t kMaxQueued = 256;
  std::thread worker_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Copy> queue_;
  std::vector<Copy> spare_;
  bool closed_ = false;
  std::exception_ptr error_;
  void serve();
};

}  // namespace towsim
