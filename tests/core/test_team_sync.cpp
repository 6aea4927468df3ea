// TeamSignals (core/team_sync.hpp): one thread of a team waits for another.
#include <gtest/gtest.h>
#include <omp.h>

#include <vector>

#include "core/team_sync.hpp"

using runout::core::TeamSignals;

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
