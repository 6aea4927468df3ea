// TeamSignals and TeamStamps (core/team_sync.hpp): one thread of a team waits for another.
#include <gtest/gtest.h>
#include <omp.h>

#include <vector>

#include "core/team_sync.hpp"

using runout::core::TeamSignals;
using runout::core::TeamStamps;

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

// Many barriers in one region (the pattern of Simulation::pair_pass<.., Drift>): the serial
// part sees what every thread wrote before arriving, and every thread sees what the serial
// part wrote, at each of 2000 uses, on 1 to 4 threads (more threads than this machine's 2
// cores, where waiting threads must yield).
TEST(TeamSync, BarrierSerialPartSeesAllAndIsSeenByAll) {
  for (int nt : {1, 2, 3, 4}) {
    runout::core::TeamBarrier bar;
    std::vector<int> mine(static_cast<std::size_t>(nt) * 16, -1);  // a line per thread
    int total = 0, serial_runs = 0, missed_in_serial = 0, unseen = 0;
#pragma omp parallel num_threads(nt) reduction(+ : unseen)
    {
      const int t = omp_get_thread_num(), team = omp_get_num_threads();
      for (int use = 0; use < 2000; ++use) {
        mine[static_cast<std::size_t>(t) * 16] = use + t;
        bar.arrive_and_wait(team, [&] {
          int s = 0;
          for (int u = 0; u < team; ++u) {
            missed_in_serial += mine[static_cast<std::size_t>(u) * 16] != use + u;
            s += mine[static_cast<std::size_t>(u) * 16];
          }
          total = s;
          ++serial_runs;
        });
        unseen += total != use * team + team * (team - 1) / 2;
      }
    }
    EXPECT_EQ(serial_runs, 2000) << nt << " threads";
    EXPECT_EQ(missed_in_serial, 0) << nt << " threads";
    EXPECT_EQ(unseen, 0) << nt << " threads";
  }
}

// TeamStamps: thread 0 writes a buffer and posts count v with a value, 5000 times; thread 1
// waits for each count and must see the buffer written for it and the value posted with it.
// Thread 0 runs up to kValues - 1 counts ahead of what thread 1 has acknowledged (the
// caller's part, as in Simulation::pair_pass()), writing one buffer per count modulo
// kValues, so that neither a buffer nor a value is overwritten before it is read.
TEST(TeamSync, StampsShowWhatThePosterWroteAndItsValue) {
  TeamStamps st, ack;
  st.reset(2);
  ack.reset(2);
  std::vector<std::vector<std::uint64_t>> buf(TeamStamps::kValues, std::vector<std::uint64_t>(64));
  int unseen = 0, wrong = 0, team = 0;
  constexpr std::uint64_t kCounts = 5000;
#pragma omp parallel num_threads(2) reduction(+ : unseen, wrong) reduction(max : team)
  {
    team = omp_get_num_threads();
    if (team == 2 && omp_get_thread_num() == 0) {
      for (std::uint64_t v = 1; v <= kCounts; ++v) {
        if (v >= TeamStamps::kValues) ack.wait(1, v + 1 - TeamStamps::kValues);
        for (std::uint64_t& b : buf[v % TeamStamps::kValues]) b = v;
        st.post(0, v, 0.5 * static_cast<double>(v));
      }
    } else if (team == 2) {
      for (std::uint64_t v = 1; v <= kCounts; ++v) {
        st.wait(0, v);
        wrong += st.value(0, v) != 0.5 * static_cast<double>(v);
        for (std::uint64_t b : buf[v % TeamStamps::kValues]) unseen += b != v;
        ack.post(1, v);
      }
    }
  }
  ASSERT_EQ(team, 2) << "needs a team of 2";
  EXPECT_EQ(unseen, 0);
  EXPECT_EQ(wrong, 0);
}
