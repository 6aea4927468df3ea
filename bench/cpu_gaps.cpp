// When the host takes the vCPUs away from this machine, and whether it takes both at once:
// two threads, pinned one to each CPU, read the clock in a loop for a while and note every
// gap between two reads longer than 2 us (an interrupt, the guest's tick, the hypervisor
// running something else on that core). A team step of the kernel waits for the slower
// thread, so a gap on either CPU delays it, unless both CPUs have it at the same time;
// one thread is delayed only by its own CPU's gaps. Prints one JSON object: per CPU the
// number of gaps, their share of the time, their median, 90th percentile and longest, and
// the share of the time in which either CPU was in a gap (their union: what a team loses
// at most, against each CPU's own share for one thread).
//   build/bin/runout_cpu_gaps [seconds [cpu_a cpu_b]]   (default 2 s, the first two CPUs)
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <utility>
#include <vector>

#include "cpu_pair.hpp"

namespace {

using Clock = std::chrono::steady_clock;
constexpr std::chrono::nanoseconds kGap{2000};

struct Gap {
  double start_us, length_us;  // from the common start
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  const char* prog = "runout_cpu_gaps";
  if (argc != 1 && argc != 2 && argc != 4) {
    std::fprintf(stderr, "usage: %s [seconds [cpu_a cpu_b]]\n", prog);
    return 2;
  }
  double seconds = 2.0;
  if (argc >= 2) {
    char* end = nullptr;
    seconds = std::strtod(argv[1], &end);
    if (end == argv[1] || *end != '\0' || !(seconds > 0.0 && seconds <= 60.0)) {
      std::fprintf(stderr, "%s: seconds must be a number in (0, 60], got '%s'\n", prog, argv[1]);
      return 2;
    }
  }
  int cpu[2];
  if (const int rc = runout::bench::cpu_pair(prog, argc == 4 ? 2 : 0, argv + 2, cpu); rc != 0) return rc;

  std::vector<Gap> gaps[2];
  std::atomic<int> ready{0}, failed{0};
  const auto span = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  Clock::time_point start{};
  std::atomic<bool> go{false};
  auto watch = [&](int k) {
    if (!runout::bench::pin(cpu[k])) failed = 1;
    gaps[k].reserve(1 << 16);
    ++ready;
    while (!go.load(std::memory_order_acquire)) {
    }
    Clock::time_point prev = Clock::now();
    while (prev < start) prev = Clock::now();  // both from the same instant
    const Clock::time_point end = start + span;
    while (prev < end) {
      const Clock::time_point now = Clock::now();
      if (now - prev > kGap)
        gaps[k].push_back({std::chrono::duration<double, std::micro>(prev - start).count(),
                           std::chrono::duration<double, std::micro>(now - prev).count()});
      prev = now;
    }
  };
  std::thread a(watch, 0), b(watch, 1);
  while (ready.load() < 2) std::this_thread::yield();
  start = Clock::now() + std::chrono::milliseconds(10);
  go.store(true, std::memory_order_release);
  a.join();
  b.join();
  if (failed) {
    std::fprintf(stderr, "%s: cannot pin to CPU %d or %d\n", prog, cpu[0], cpu[1]);
    return 1;
  }

  const double total_us = seconds * 1e6;
  std::printf("{\"cpus\": [%d, %d], \"seconds\": %g, \"gap_threshold_us\": 2", cpu[0], cpu[1], seconds);
  std::vector<std::pair<double, double>> all;  // [start, end) of every gap on either CPU
  for (int k = 0; k < 2; ++k) {
    std::vector<double> len;
    double sum = 0.0;
    for (const Gap& g : gaps[k]) {
      len.push_back(g.length_us);
      sum += g.length_us;
      all.emplace_back(g.start_us, g.start_us + g.length_us);
    }
    std::printf(", \"cpu%d\": {\"gaps\": %zu, \"share\": %.5f, \"median_us\": %.1f, \"p90_us\": %.1f, "
                "\"max_us\": %.1f}",
                k, gaps[k].size(), sum / total_us, quantile(len, 0.5), quantile(len, 0.9), quantile(len, 1.0));
  }
  std::sort(all.begin(), all.end());
  double either = 0.0, reach = 0.0;  // every gap starts at 0 or later
  for (const auto& [a, b] : all) {
    if (a >= reach) {
      either += b - a;
      reach = b;
    } else if (b > reach) {
      either += b - reach;
      reach = b;
    }
  }
  std::printf(", \"either_share\": %.5f}\n", either / total_us);
}
