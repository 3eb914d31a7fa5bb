// A parallel loop for one run on several cores, shared with threads that have other work: the owner runs
// the loop, and helpers join it when they can, between pieces of their own work (the recorder's thread
// between two output samples, run/recorder.hpp) or while they wait for work. On two cores the second core
// then serves both the recorder and the Jacobian's colours (coupling/newton_matrix.hpp), where a fork-join
// team (OpenMP) of its own put three busy threads on two cores.
//
// Members: 0 is the owner (the thread that calls run), 1 .. external are helpers with other work of their
// own, which call assist(member) when they can, and the rest are threads of the loop's own that only wait
// for loops. Every index runs exactly once, on whichever member claims it first: when body(i, member)
// writes only what index i owns and uses member's own workspace, the results are the same bit for bit
// whichever member ran each index, and whatever the number of members.
#pragma once
#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace towsim {

class SharedLoop {
 public:
  /// members >= 1 in all, `external` of them helpers with work of their own (members 1 .. external); the
  /// other members - 1 - external are threads of the loop's own.
  SharedLoop(int members, int external);
  ~SharedLoop();
  SharedLoop(const SharedLoop&) = delete;
  SharedLoop& operator=(const SharedLoop&) = delete;
  int members() const { return members_; }

  /// Runs body(i, member) for every i in [0, n), on the calling thread (member 0) and on the helpers that
  /// join; returns when every index is done. Rethrows the first exception a body threw (the other indices
  /// still run). Only one thread, the owner, calls it.
  void run(int n, const std::function<void(int, int)>& body);
  /// A loop is running that helper `member` has not joined yet (cheap; for a helper's wait condition).
  bool pending(int member) const {
    return active_.load(std::memory_order_acquire) && seen_[member] != generation_.load(std::memory_order_acquire);
  }
  /// Called by helper `member` (1 .. external) from its own thread: takes part in the running loop until
  /// every index is claimed; returns at once when no loop runs or it has joined this one already.
  void assist(int member);
  /// Called when a loop starts, for helper `member` to wake up from its own wait (it then calls assist).
  void on_start(int member, std::function<void()> wake) { wake_[member] = std::move(wake); }

 private:
  const int members_;
  std::mutex mu_;
  std::condition_variable cv_;  ///< a loop started (own threads), a helper left the loop (the owner)
  std::atomic<bool> active_{false};
  std::atomic<long> generation_{0};
  std::atomic<int> next_{0};
  int n_ = 0, joined_ = 0;
  bool stop_ = false;
  const std::function<void(int, int)>* body_ = nullptr;
  std::exception_ptr error_;
  std::vector<long> seen_;  ///< per member: the last loop it joined (written by that member only)
  std::vector<std::function<void()>> wake_;
  std::vector<std::thread> own_;
  void claim(int member);
};

}  // namespace towsim
