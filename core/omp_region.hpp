#pragma once
// Parallel regions that cost nothing on one thread. A region entered with one thread, or
// with a false if-clause, still ends in libgomp's team barrier, which makes a futex system
// call (strace: 3 per step, one per region), 1.5-2.5 us each on a shared VM. That was most
// of a small scene's step (4.5 of 5 us for 24 disks), and made
// HardCases.PackedColumnDoesNotCreepOverAMillionSteps take 8-19 s; a list build on one
// thread made 4 (bench/RESULTS.md). The same body runs in the same order either way, so
// results do not change.
#include <omp.h>

#include <cstdint>

namespace runout::core {

/// Calls body(k) for k = 0 .. n-1: on the OpenMP team when `parallel` and the team has more
/// than one thread, else in a plain loop.
template <class F>
inline void for_each_index(std::int64_t n, bool parallel, F&& body) {
  if (parallel && omp_get_max_threads() > 1) {
#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < n; ++k) body(k);
  } else {
    for (std::int64_t k = 0; k < n; ++k) body(k);
  }
}

/// Calls body(t, nt) on each thread t of a team of nt (a region of num_threads(threads)),
/// or body(0, 1) without a region when threads <= 1.
template <class F>
inline void in_team(int threads, F&& body) {
  if (threads > 1) {
#pragma omp parallel num_threads(threads)
    body(omp_get_thread_num(), omp_get_num_threads());
  } else {
    body(0, 1);
  }
}

}  // namespace runout::core
