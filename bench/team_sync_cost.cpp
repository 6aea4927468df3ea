// What synchronising a team of threads costs on this machine (core/team_sync.hpp,
// docs/kernel.md, Threads): an empty OpenMP parallel region, and the same region with one
// '#pragma omp barrier' or one TeamSignals post and wait (thread t waits for t + 1) inside;
// and, inside one region (the kernel's run of steps), a '#pragma omp barrier' and a
// TeamBarrier with an empty serial part, each in a loop. Prints the median over 7
// repetitions of 100,000 regions or loop turns each, in microseconds per region or turn.
//   build/bin/runout_team_sync_cost [threads]   (default 2)
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "core/team_sync.hpp"

namespace {

constexpr int kRegions = 100000;

template <class Setup, class Body>
double median_us(int nt, Setup&& setup, Body&& body) {
  std::vector<double> us;
  for (int rep = 0; rep < 7; ++rep) {
    const double t0 = omp_get_wtime();
    for (int k = 0; k < kRegions; ++k) {
      setup();
#pragma omp parallel num_threads(nt)
      body(omp_get_thread_num(), omp_get_num_threads());
    }
    us.push_back((omp_get_wtime() - t0) / kRegions * 1e6);
  }
  std::nth_element(us.begin(), us.begin() + 3, us.end());
  return us[3];
}

// Microseconds per turn of a loop of kRegions turns inside one region, median of 7.
template <class Body>
double median_loop_us(int nt, Body&& body) {
  std::vector<double> us;
  for (int rep = 0; rep < 7; ++rep) {
    double dt = 0.0;
#pragma omp parallel num_threads(nt)
    {
      const int t = omp_get_thread_num(), n = omp_get_num_threads();
#pragma omp barrier
      const double t0 = omp_get_wtime();
      for (int k = 0; k < kRegions; ++k) body(t, n);
      if (t == 0) dt = omp_get_wtime() - t0;
    }
    us.push_back(dt / kRegions * 1e6);
  }
  std::nth_element(us.begin(), us.begin() + 3, us.end());
  return us[3];
}

}  // namespace

int main(int argc, char** argv) {
  const int nt = argc > 1 ? std::atoi(argv[1]) : 2;
  if (nt < 1 || nt > 256) {
    std::fprintf(stderr, "runout_team_sync_cost: threads must be 1 to 256, got '%s'\n", argv[1]);
    return 2;
  }
  runout::core::TeamSignals signals;
  const double empty = median_us(nt, [] {}, [](int, int) {});
  const double omp_barrier = median_us(nt, [] {}, [](int, int) {
#pragma omp barrier
  });
  const double signal = median_us(nt, [&] { signals.reset(nt); }, [&](int t, int n) {
    signals.post(t);
    if (t + 1 < n) signals.wait(t + 1);
  });
  const double loop_omp_barrier = median_loop_us(nt, [](int, int) {
#pragma omp barrier
  });
  runout::core::TeamBarrier bar;
  int serial_runs = 0;
  const double loop_team_barrier = median_loop_us(nt, [&](int, int n) {
    bar.arrive_and_wait(n, [&] { ++serial_runs; });
  });
  std::printf("{\"threads\": %d, \"regions\": %d, \"us_empty_region\": %.3f, "
              "\"us_region_with_omp_barrier\": %.3f, \"us_region_with_signal_wait\": %.3f, "
              "\"us_omp_barrier_in_loop\": %.3f, \"us_team_barrier_in_loop\": %.3f, "
              "\"team_barrier_serial_parts\": %d}\n",
              nt, kRegions, empty, omp_barrier, signal, loop_omp_barrier, loop_team_barrier,
              serial_runs);
}
