#include "towsim/parallel/shared_loop.hpp"

#include <algorithm>
#include <utility>

namespace towsim {

SharedLoop::SharedLoop(int members, int external)
    : members_(std::max(1, members)), seen_(static_cast<std::size_t>(members_), 0), wake_(static_cast<std::size_t>(members_)) {
  for (int k = std::clamp(external + 1, 1, members_); k < members_; ++k)
    own_.emplace_back([this, k] {
      for (;;) {
        {
          std::unique_lock<std::mutex> lock(mu_);
          cv_.wait(lock, [&] { return stop_ || pending(k); });
          if (stop_) return;
        }
        assist(k);
      }
    });
}

SharedLoop::~SharedLoop() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  for (auto& t : own_) t.join();
}

void SharedLoop::claim(int member) {
  for (int i = next_.fetch_add(1); i < n_; i = next_.fetch_add(1)) {
    try {
      (*body_)(i, member);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu_);
      if (!error_) error_ = std::current_exception();
    }
  }
}

void SharedLoop::run(int n, const std::function<void(int, int)>& body) {
  if (members_ == 1 || n <= 1) {
    for (int i = 0; i < n; ++i) body(i, 0);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    body_ = &body;
    n_ = n;
    next_.store(0);
    error_ = nullptr;
    generation_.fetch_add(1, std::memory_order_release);
    active_.store(true, std::memory_order_release);
  }
  cv_.notify_all();
  for (const auto& wake : wake_)
    if (wake) wake();
  claim(0);
  std::exception_ptr error;
  {
    std::unique_lock<std::mutex> lock(mu_);
    active_.store(false, std::memory_order_release);  // no one joins now; wait for those inside
    cv_.wait(lock, [&] { return joined_ == 0; });
    body_ = nullptr;
    error = std::exchange(error_, nullptr);
  }
  if (error) std::rethrow_exception(error);
}

void SharedLoop::assist(int member) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    const long g = generation_.load();
    if (!active_.load() || seen_[member] == g) return;
    seen_[member] = g;
    ++joined_;
  }
  claim(member);
  {
    std::lock_guard<std::mutex> lock(mu_);
    --joined_;
  }
  cv_.notify_all();
}

}  // namespace towsim
