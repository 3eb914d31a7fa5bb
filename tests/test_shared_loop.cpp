// The loop that one run shares between its threads (parallel/shared_loop.hpp): every index once, on the
// owner, on the loop's own threads, and on a helper busy with work of its own that joins between pieces
// of it; an exception in a body reaches the owner; a helper that never joins costs nothing but its share.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "towsim/parallel/shared_loop.hpp"

using towsim::SharedLoop;

namespace {

// Runs `loops` loops of n indices; each index records the member that ran it and is counted. With
// `wait_for_helper`, the owner's first index of the first loop waits (up to 10 s) until another member has
// run an index: a loop that no helper ever joins then shows as by_member[1..] all zero.
void run_loops(SharedLoop& loop, int loops, int n, std::vector<int>& count, std::vector<long>& by_member,
               bool wait_for_helper = false) {
  count.assign(static_cast<std::size_t>(n), 0);
  by_member.assign(static_cast<std::size_t>(loop.members()), 0);
  std::vector<std::atomic<int>> c(static_cast<std::size_t>(n));
  std::vector<std::atomic<long>> b(static_cast<std::size_t>(loop.members()));
  std::atomic<long> by_helpers{0};
  bool waited = !wait_for_helper;
  for (int k = 0; k < loops; ++k)
    loop.run(n, [&](int i, int member) {
      c[i].fetch_add(1);
      b[member].fetch_add(1);
      if (member != 0) by_helpers.fetch_add(1);
      if (member == 0 && !waited) {
        waited = true;
        const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        while (by_helpers.load() == 0 && std::chrono::steady_clock::now() < until) std::this_thread::yield();
      }
      volatile double s = 0.0;  // some work, so that the members overlap
      for (int q = 0; q < 2000; ++q) s = s + q * 1e-9;
    });
  for (int i = 0; i < n; ++i) count[i] = c[i].load();
  for (int m = 0; m < loop.members(); ++m) by_member[m] = b[m].load();
}

}  // namespace

TEST_CASE("a shared loop runs every index exactly once, on one member or several", "[parallel]") {
  std::vector<int> count;
  std::vector<long> by_member;
  for (int members : {1, 2, 3}) {
    SharedLoop loop(members, 0);  // the owner and members - 1 threads of the loop's own
    CHECK(loop.members() == members);
    run_loops(loop, 200, 52, count, by_member, members > 1);
    for (int c : count) CHECK(c == 200);
    long total = 0;
    for (long b : by_member) total += b;
    CHECK(total == 200 * 52);
    if (members > 1) CHECK(total > by_member[0]);  // the loop's own threads took part
  }
  SharedLoop loop(2, 0);
  loop.run(0, [](int, int) { FAIL("no index"); });
  int single = 0;
  loop.run(1, [&](int i, int member) { single += 1 + i + member; });  // one index: on the owner
  CHECK(single == 1);
}

TEST_CASE("a helper busy with its own work joins a shared loop between its pieces, or not at all", "[parallel]") {
  SharedLoop loop(2, 1);  // the owner and one helper with work of its own (member 1)
  std::mutex mu;
  std::condition_variable cv;
  std::atomic<bool> stop{false};
  std::atomic<long> pieces{0};
  loop.on_start(1, [&] {
    { std::lock_guard<std::mutex> lock(mu); }
    cv.notify_all();
  });
  // The helper: pieces of its own work, and the loop's indices between them and while it waits.
  std::thread helper([&] {
    while (!stop) {
      for (int q = 0; q < 5; ++q) {
        if (loop.pending(1)) loop.assist(1);
        volatile double s = 0.0;
        for (int k = 0; k < 20000; ++k) s = s + k * 1e-9;
        ++pieces;
      }
      std::unique_lock<std::mutex> lock(mu);
      cv.wait_for(lock, std::chrono::milliseconds(1), [&] { return stop || loop.pending(1); });
    }
  });
  std::vector<int> count;
  std::vector<long> by_member;
  run_loops(loop, 300, 52, count, by_member, true);
  stop = true;
  cv.notify_all();
  helper.join();
  for (int c : count) CHECK(c == 300);
  CHECK(by_member[0] + by_member[1] == 300 * 52);
  CHECK(by_member[0] > 0);  // the owner never waits for the helper to start
  CHECK(by_member[1] > 0);  // the helper joined between its pieces
  CHECK(pieces > 0);

  // A helper that never calls assist: the owner runs every index itself.
  SharedLoop idle(2, 1);
  run_loops(idle, 3, 10, count, by_member);
  for (int c : count) CHECK(c == 3);
  CHECK(by_member[0] == 30);
  CHECK(by_member[1] == 0);
}

TEST_CASE("a shared loop hands a body's exception to the owner and runs the other indices", "[parallel]") {
  SharedLoop loop(3, 0);
  std::atomic<int> ran{0};
  CHECK_THROWS_WITH(loop.run(40,
                             [&](int i, int) {
                               ++ran;
                               if (i == 17) throw std::runtime_error("index 17 failed");
                             }),
                    "index 17 failed");
  CHECK(ran == 40);
  ran = 0;
  loop.run(40, [&](int, int) { ++ran; });  // the next loop runs as usual
  CHECK(ran == 40);
}
