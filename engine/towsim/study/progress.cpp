#include "towsim/study/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace towsim::study {

namespace {
constexpr auto kTerminalPeriod = std::chrono::milliseconds(250);
constexpr auto kLogPeriod = std::chrono::seconds(3);
}  // namespace

Progress::Progress(std::size_t total, bool on, std::string label)
    : total_(total), on_(on), tty_(isatty(2) != 0), label_(std::move(label)), t0_(std::chrono::steady_clock::now()) {
  if (on_) thread_ = std::thread([this] { loop(); });
}

Progress::~Progress() {
  {
    std::lock_guard<std::mutex> l(m_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (on_) print(true);
}

void Progress::loop() {
  std::unique_lock<std::mutex> l(m_);
  while (!stop_) {
    if (tty_) cv_.wait_for(l, kTerminalPeriod);
    else cv_.wait_for(l, kLogPeriod);
    if (!stop_) print(false);
  }
}

void Progress::print(bool last) {
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  const std::size_t d = done.load(), f = failed.load();
  const double rate = el > 0 ? static_cast<double>(d) / el : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - d) / rate : 0.0;
  char line[256];
  if (tty_) {
    const int w = 30, fill = total_ ? static_cast<int>(w * d / total_) : w;
    std::snprintf(line, sizeof line, "\r[%.*s%*s] %zu/%zu done, %zu failed, %.1f cases/s, ETA %.0f s ", fill,
                  "##############################", w - fill, "", d, total_, f, rate, eta);
    std::fputs(line, stderr);
    if (last) std::fputs("\n", stderr);
  } else {
    std::snprintf(line, sizeof line, "%s: %zu/%zu done, %zu failed, %.1f cases/s, %.0f s elapsed, ETA %.0f s\n",
                  label_.c_str(), d, total_, f, rate, el, eta);
    std::fputs(line, stderr);
  }
  std::fflush(stderr);
}

}  // namespace towsim::study
