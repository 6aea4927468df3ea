// How long a cache line takes to go from one CPU to another and back, as the host places
// this machine's vCPUs at the moment: two threads, pinned one to each CPU, pass a counter
// back and forth through one atomic (each waits for the other's store, then stores). A
// team step of the kernel waits on such transfers at its barrier and hand-offs, and reads
// the other thread's boundary disks through them (docs/kernel.md, Threads). On this
// project's shared 2-vCPU machines the round trip moved between 96 and 1122 ns within
// one hour (bench/RESULTS.md, run 26), so bench/kernel_vs_lammps.py records it with
// every rep. Prints one JSON object: the median and the extremes over 9 batches of 20,000
// round trips, in nanoseconds per round trip.
//   build/bin/runout_core_to_core [cpu_a cpu_b]   (default: the first two CPUs allowed)
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "cpu_pair.hpp"

namespace {

constexpr int kBatches = 9;
constexpr long kRoundTrips = 20000;

}  // namespace

int main(int argc, char** argv) {
  int cpu[2];
  if (argc != 1 && argc != 3) {
    std::fprintf(stderr, "usage: runout_core_to_core [cpu_a cpu_b]\n");
    return 2;
  }
  if (const int rc = runout::bench::cpu_pair("runout_core_to_core", argc - 1, argv + 1, cpu); rc != 0) return rc;
  using runout::bench::pin;
  if (!pin(cpu[0])) {
    std::fprintf(stderr, "runout_core_to_core: cannot pin to CPU %d\n", cpu[0]);
    return 1;
  }
  alignas(64) std::atomic<long> ball{0};  // odd: the partner's turn, even: ours
  std::atomic<int> partner_pinned{0};      // 1 pinned, -1 could not pin: it stops
  std::vector<double> ns;
  std::thread partner([&] {
    partner_pinned = pin(cpu[1]) ? 1 : -1;
    if (partner_pinned < 0) return;
    for (long k = 1; k <= 2 * kRoundTrips * kBatches; k += 2) {
      while (ball.load(std::memory_order_acquire) != k) {
      }
      ball.store(k + 1, std::memory_order_release);
    }
  });
  while (partner_pinned == 0) std::this_thread::yield();
  if (partner_pinned < 0) {
    partner.join();
    std::fprintf(stderr, "runout_core_to_core: cannot pin to CPU %d\n", cpu[1]);
    return 1;
  }
  long k = 0;
  for (int b = 0; b < kBatches; ++b) {
    const auto t0 = std::chrono::steady_clock::now();
    for (long r = 0; r < kRoundTrips; ++r, k += 2) {
      ball.store(k + 1, std::memory_order_release);
      while (ball.load(std::memory_order_acquire) != k + 2) {
      }
    }
    const std::chrono::duration<double, std::nano> dt = std::chrono::steady_clock::now() - t0;
    ns.push_back(dt.count() / kRoundTrips);
  }
  partner.join();
  std::sort(ns.begin(), ns.end());
  std::printf("{\"cpus\": [%d, %d], \"round_trips\": %ld, \"round_trip_ns\": %.1f, "
              "\"round_trip_ns_min\": %.1f, \"round_trip_ns_max\": %.1f}\n",
              cpu[0], cpu[1], kRoundTrips * kBatches, ns[kBatches / 2], ns.front(), ns.back());
}
