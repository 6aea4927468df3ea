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
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

namespace {

constexpr int kBatches = 9;
constexpr long kRoundTrips = 20000;

bool pin(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

bool parse_cpu(const char* text, int& cpu) {
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || v < 0 || v >= CPU_SETSIZE) return false;
  cpu = static_cast<int>(v);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  int cpu[2] = {-1, -1};
  if (argc == 3) {
    for (int k = 0; k < 2; ++k)
      if (!parse_cpu(argv[k + 1], cpu[k])) {
        std::fprintf(stderr, "runout_core_to_core: CPU %d must be a CPU number, got '%s'\n",
                     k + 1, argv[k + 1]);
        return 2;
      }
  } else if (argc == 1) {
    cpu_set_t allowed;
    if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) {
      std::perror("runout_core_to_core: sched_getaffinity");
      return 1;
    }
    for (int c = 0, k = 0; c < CPU_SETSIZE && k < 2; ++c)
      if (CPU_ISSET(c, &allowed)) cpu[k++] = c;
  } else {
    std::fprintf(stderr, "usage: runout_core_to_core [cpu_a cpu_b]\n");
    return 2;
  }
  if (cpu[0] < 0 || cpu[1] < 0) {
    std::fprintf(stderr, "runout_core_to_core: needs two CPUs; this process may use one\n");
    return 1;
  }
  if (cpu[0] == cpu[1]) {  // the two threads would take turns on one CPU, a time slice each
    std::fprintf(stderr, "runout_core_to_core: the two CPUs must differ, got %d twice\n", cpu[0]);
    return 2;
  }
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
