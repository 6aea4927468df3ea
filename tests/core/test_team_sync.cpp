// TeamSignals and TeamMaxBarrier (core/team_sync.hpp): waits between the threads of a team.
#include <gtest/gtest.h>
#include <omp.h>

#include <vector>

#include "core/team_sync.hpp"

using runout::core::TeamMaxBarrier;
using runout::core::TeamSignals;

// Every thread gets the largest value brought, and sees what every thread wrote before it
// arrived; 2000 uses of one barrier, on 1 to 4 threads (more than this machine's 2 cores:
// the waiting threads must yield for the others to arrive).
TEST(TeamSync, MaxBarrierGivesEveryThreadTheLargestValue) {
  for (int nt : {1, 2, 3, 4}) {
    TeamMaxBarrier b;
    std::vector<double> data(static_cast<std::size_t>(nt));
    int wrong = 0, unseen = 0;
    for (int use = 0; use < 2000; ++use) {
      b.reset(nt);
      const int big = use % nt;  // the thread with the largest value this time
#pragma omp parallel num_threads(nt) reduction(+ : wrong, unseen)
      {
        const int t = omp_get_thread_num(), team = omp_get_num_threads();
        data[static_cast<std::size_t>(t)] = use + 0.5 * t;
        const double v = t == big % team ? 1000.0 + use : static_cast<double>(t);
        const double m = b.arrive_max(t, team, v);
        wrong += m != 1000.0 + use;
        for (int s = 0; s < team; ++s) unseen += data[static_cast<std::size_t>(s)] != use + 0.5 * s;
      }
    }
    EXPECT_EQ(wrong, 0) << nt << " threads";
    EXPECT_EQ(unseen, 0) << nt << " threads";
  }
}

// A chain of waits: thread t waits for thread t + 1's signal and then reads what it wrote
// before posting (the pattern of Simulation::pair_pass()). 2000 uses, 1 to 4 threads.
TEST(TeamSync, SignalsShowWhatThePosterWrote) {
  for (int nt : {1, 2, 3, 4}) {
    TeamSignals sig;
    std::vector<std::vector<int>> buf(static_cast<std::size_t>(nt), std::vector<int>(64));
    int unseen = 0;
    for (int use = 0; use < 2000; ++use) {
      sig.reset(nt);
#pragma omp parallel num_threads(nt) reduction(+ : unseen)
      {
        const int t = omp_get_thread_num(), team = omp_get_num_threads();
        for (int& v : buf[static_cast<std::size_t>(t)]) v = use * 8 + t;
        sig.post(t);
        if (t + 1 < team) {
          sig.wait(t + 1);
          for (int v : buf[static_cast<std::size_t>(t + 1)]) unseen += v != use * 8 + t + 1;
        }
      }
    }
    EXPECT_EQ(unseen, 0) << nt << " threads";
  }
}
