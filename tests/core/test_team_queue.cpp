// TeamQueue (core/team_queue.hpp): shares of work items per thread, with stealing.
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "core/team_queue.hpp"

using runout::core::TeamQueue;

namespace {

// Runs n items in nt shares of n/nt; returns, per item, how often it ran and which share
// and thread ran it. The first item of share 0 waits until some other thread has taken
// an item of share 0 (or 10 s pass), as a preempted thread would.
struct Ran {
  std::vector<int> count, share, thread;
  bool stolen = false;
  int team = 0;  // threads the region got
};
Ran run_items(int nt, std::uint32_t n, bool hold_share_0) {
  TeamQueue q;
  q.reset(nt);
  for (int s = 0; s < nt; ++s)
    q.set(s, n * static_cast<std::uint32_t>(s) / nt, n * static_cast<std::uint32_t>(s + 1) / nt);
  std::vector<std::atomic<int>> count(n);
  Ran r;
  r.share.assign(n, -1);
  r.thread.assign(n, -1);
  std::atomic<bool> stolen{false};
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
#pragma omp single nowait
    r.team = omp_get_num_threads();
    q.run(t, [&](int s, std::uint32_t k) {
      count[k].fetch_add(1);
      r.share[k] = s;
      r.thread[k] = t;
      if (s == 0 && t != 0) stolen = true;
      if (hold_share_0 && t == 0 && k == 0) {
        const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        while (!stolen && std::chrono::steady_clock::now() < until)
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    });
  }
  for (auto& c : count) r.count.push_back(c.load());
  r.stolen = stolen;
  return r;
}

}  // namespace

// Every item runs exactly once, in its own share's numbering, on any team size (1 to 4
// threads, more than this machine's 2 cores: preemption makes the threads steal).
TEST(TeamQueue, EveryItemRunsOnce) {
  for (int nt : {1, 2, 3, 4}) {
    const Ran r = run_items(nt, 1000, false);
    for (std::uint32_t k = 0; k < 1000; ++k) {
      ASSERT_EQ(r.count[k], 1) << "item " << k << ", " << nt << " threads";
      int share = 0;  // share s holds [1000 s / nt, 1000 (s + 1) / nt)
      while (k >= 1000u * static_cast<std::uint32_t>(share + 1) / static_cast<std::uint32_t>(nt)) ++share;
      EXPECT_EQ(r.share[k], share) << "item " << k << ", " << nt << " threads";
    }
  }
}

// A thread held up at its first item: the other takes the rest of its share, from the back,
// and still every item runs once.
TEST(TeamQueue, AHeldUpThreadsShareIsTakenOver) {
  const Ran r = run_items(2, 200, true);
  if (r.team < 2) GTEST_SKIP() << "the OpenMP runtime gave one thread";
  ASSERT_TRUE(r.stolen) << "share 0 was not taken over within 10 s";
  int by_other = 0;
  for (std::uint32_t k = 0; k < 200; ++k) {
    ASSERT_EQ(r.count[k], 1) << "item " << k;
    if (r.share[k] == 0 && r.thread[k] == 1) ++by_other;
  }
  // Thread 1 finishes its own 100 items and then share 0 from its back, until the two
  // meet (thread 0 naps 1 ms at a time and then takes the front again).
  EXPECT_GE(by_other, 1);
  std::printf("[ measured ] items of share 0 (100) run by thread 1: %d\n", by_other);
}
