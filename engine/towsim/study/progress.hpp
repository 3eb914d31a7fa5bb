// Progress of a study: on a terminal a bar redrawn four times a second, otherwise (a log, a batch job) one
// line every 3 s: cases done of total, failed, rate and estimated time left. Written to standard error from
// a thread of its own; the last line when the object is destroyed.
#pragma once
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <string>
#include <thread>

namespace towsim::study {

class Progress {
 public:
  /// `label` starts every line (e.g. the study name); nothing is printed when `on` is false.
  Progress(std::size_t total, bool on, std::string label = "progress");
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  std::atomic<std::size_t> done{0}, failed{0};

 private:
  std::size_t total_;
  bool on_, stop_ = false, tty_;
  std::string label_;
  std::chrono::steady_clock::time_point t0_;
  std::mutex m_;
  std::condition_variable cv_;
  std::thread thread_;
  void loop();
  void print(bool last);
};

}  // namespace towsim::study
