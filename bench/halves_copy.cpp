// What the list build's re-ordering loops cost when two threads each take half of the same
// arrays, against an array set of their own. Particles::reorder_part() gathers two arrays
// through the permutation into scratch, then copies them back, each thread over its half of
// the disks; at 5k disks on 2 threads, vCPUs far apart, those loops took as long as on one
// thread for all the disks (bench/RESULTS.md, 2026-12-24 morning). Each loop is about half
// a microsecond long, and at the middle of every array the two halves share a cache line
// and a page. This program runs the same two loops (a near-identity permutation, as between
// two builds) with both threads pinned, started together by a barrier per repetition, in
// three layouts: one thread over all n; two threads over the halves of one set of arrays;
// two threads over n/2 each in arrays of their own. Prints one JSON object: the median time
// per repetition of each loop, in nanoseconds, for each layout and thread.
//   build/bin/runout_halves_copy [n [cpu_a cpu_b]]   (default: 5000, the first two CPUs allowed)
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <utility>
#include <vector>

#include "cpu_pair.hpp"

namespace {

using runout::bench::pin;

constexpr int kReps = 4000;  // each ~1 us: long enough for medians, short beside the machine's noise

// Two arrays, their scratch and the permutation: what one call of detail::permute() reads
// and writes (core/particles.hpp).
struct Arrays {
  std::vector<double> a, b, ta, tb;
  std::vector<std::uint32_t> order;
  explicit Arrays(std::size_t n) : a(n), b(n), ta(n), tb(n), order(n) {
    for (std::size_t i = 0; i < n; ++i) {
      a[i] = static_cast<double>(i);
      b[i] = -static_cast<double>(i);
      order[i] = static_cast<std::uint32_t>(i);
    }
    for (std::size_t i = 0; i + 1 < n; i += 7) std::swap(order[i], order[i + 1]);  // a few disks changed cell
  }
};

__attribute__((noinline)) void gather(Arrays& s, std::size_t k0, std::size_t k1) {
  const double* __restrict a = s.a.data();
  const double* __restrict b = s.b.data();
  double* __restrict ta = s.ta.data();
  double* __restrict tb = s.tb.data();
  const std::uint32_t* __restrict o = s.order.data();
  for (std::size_t k = k0; k < k1; ++k) {
    ta[k] = a[o[k]];
    tb[k] = b[o[k]];
  }
}

__attribute__((noinline)) void copy_back(Arrays& s, std::size_t k0, std::size_t k1) {
  double* __restrict a = s.a.data();
  double* __restrict b = s.b.data();
  const double* __restrict ta = s.ta.data();
  const double* __restrict tb = s.tb.data();
  for (std::size_t k = k0; k < k1; ++k) a[k] = ta[k];
  for (std::size_t k = k0; k < k1; ++k) b[k] = tb[k];
}

// A barrier for two threads that spins (as core/team_sync.hpp's waits do).
class SpinBarrier {
 public:
  void arrive_and_wait() {
    const unsigned gen = gen_.load(std::memory_order_acquire);
    if (count_.fetch_add(1, std::memory_order_acq_rel) == 1) {
      count_.store(0, std::memory_order_relaxed);
      gen_.store(gen + 1, std::memory_order_release);
    } else {
      while (gen_.load(std::memory_order_acquire) == gen) {
      }
    }
  }

 private:
  alignas(64) std::atomic<unsigned> count_{0};
  alignas(64) std::atomic<unsigned> gen_{0};
};

struct Timing {
  double gather_ns = 0.0, copy_ns = 0.0;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Runs the loops kReps times on [k0, k1) of s, after `sync` each time; medians.
template <class Sync>
Timing time_loops(Arrays& s, std::size_t k0, std::size_t k1, Sync&& sync) {
  std::vector<double> g(kReps), c(kReps);
  for (int r = 0; r < kReps; ++r) {
    sync();
    const auto t0 = std::chrono::steady_clock::now();
    gather(s, k0, k1);
    const auto t1 = std::chrono::steady_clock::now();
    copy_back(s, k0, k1);
    const auto t2 = std::chrono::steady_clock::now();
    g[static_cast<std::size_t>(r)] = std::chrono::duration<double, std::nano>(t1 - t0).count();
    c[static_cast<std::size_t>(r)] = std::chrono::duration<double, std::nano>(t2 - t1).count();
  }
  return {median(g), median(c)};
}

// Two threads, pinned to cpu0 and cpu1; thread t runs body(t). False if either could not
// be pinned (the timings are then not of those CPUs).
template <class F>
bool on_two(int cpu0, int cpu1, F&& body) {
  bool pinned1 = false;
  std::thread other([&] {
    pinned1 = pin(cpu1);
    body(1);
  });
  const bool pinned0 = pin(cpu0);
  body(0);
  other.join();
  return pinned0 && pinned1;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t n = 5000;
  if (argc > 1) {
    char* end = nullptr;
    const long v = std::strtol(argv[1], &end, 10);
    if (end == argv[1] || *end != '\0' || v < 16 || v > 100000000) {
      std::fprintf(stderr, "runout_halves_copy: n '%s' is not a whole number from 16 to 1e8\n", argv[1]);
      return 2;
    }
    n = static_cast<std::size_t>(v);
  }
  int cpu[2];
  if (argc == 3 || argc > 4) {
    std::fprintf(stderr, "usage: runout_halves_copy [n [cpu_a cpu_b]]\n");
    return 2;
  }
  if (const int rc = runout::bench::cpu_pair("runout_halves_copy", argc == 4 ? 2 : 0, argv + 2, cpu); rc != 0)
    return rc;
  const int cpu0 = cpu[0], cpu1 = cpu[1];

  Timing one;
  {
    Arrays s(n);
    if (!pin(cpu0)) {
      std::fprintf(stderr, "runout_halves_copy: cannot pin to CPU %d\n", cpu0);
      return 1;
    }
    one = time_loops(s, 0, n, [] {});
  }
  bool pinned = true;
  Timing shared[2], own[2];
  {
    Arrays s(n);
    SpinBarrier bar;
    pinned = pinned && on_two(cpu0, cpu1, [&](int t) {
      const std::size_t k0 = t == 0 ? 0 : n / 2, k1 = t == 0 ? n / 2 : n;
      shared[t] = time_loops(s, k0, k1, [&] { bar.arrive_and_wait(); });
    });
  }
  {
    SpinBarrier bar;
    pinned = pinned && on_two(cpu0, cpu1, [&](int t) {
      Arrays s(n / 2);  // allocated by the thread that uses it
      own[t] = time_loops(s, 0, n / 2, [&] { bar.arrive_and_wait(); });
    });
  }
  if (!pinned) {
    std::fprintf(stderr, "runout_halves_copy: cannot pin to CPUs %d and %d\n", cpu0, cpu1);
    return 1;
  }
  std::printf(
      "{\"n\": %zu, \"cpus\": [%d, %d], \"one_thread_all\": {\"gather_ns\": %.0f, \"copy_ns\": %.0f}, "
      "\"two_threads_halves_of_one_set\": [{\"gather_ns\": %.0f, \"copy_ns\": %.0f}, {\"gather_ns\": %.0f, "
      "\"copy_ns\": %.0f}], \"two_threads_own_sets\": [{\"gather_ns\": %.0f, \"copy_ns\": %.0f}, "
      "{\"gather_ns\": %.0f, \"copy_ns\": %.0f}]}\n",
      n, cpu0, cpu1, one.gather_ns, one.copy_ns, shared[0].gather_ns, shared[0].copy_ns, shared[1].gather_ns,
      shared[1].copy_ns, own[0].gather_ns, own[0].copy_ns, own[1].gather_ns, own[1].copy_ns);
  return 0;
}
