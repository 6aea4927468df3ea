#pragma once
// Synchronisation of an OpenMP team, cheaper than a region per step: on this project's
// 2-core machines a region's entry and exit cost ~3.4 us, a barrier in it ~1.6 us more, a
// post and wait ~0.4 us (bench/team_sync_cost.cpp, bench/RESULTS.md).
// - TeamSignals: one thread waits for another, where a barrier would hold up all of them.
// - TeamStamps: per thread, how far it has got (a count of steps, say), for teams whose
//   threads may be a step or more apart.
// - TeamBarrier: a barrier whose last thread to arrive runs a serial part before the others
//   go on: one wait, where an OpenMP barrier, a 'single' and its barrier take two.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace runout::core {

/// Returns once done() holds. Spins first, with the CPU's pause hint between tests, for up
/// to kSpinMicroseconds; then yields its core between tests, for teams larger than the
/// machine. The spin is timed, not counted: a test costs 0.4 ns without the hint and 20 ns
/// with it on this project's machines, and it differs between CPUs. On those machines (a
/// paravirtualised guest) a yield is a system call of microseconds: yielding after 1024
/// plain tests (0.4 us) put such calls on the critical path of every step that waited
/// (bench/RESULTS.md, run 25).
template <class Done>
inline void spin_until(Done&& done) {
  constexpr int kTestsPerClockRead = 64;
  constexpr auto kSpinMicroseconds = std::chrono::microseconds(50);
  auto spin = [&done] {
    for (int k = 0; k < kTestsPerClockRead; ++k) {
      if (done()) return true;
#if defined(__x86_64__) || defined(__i386__)
      _mm_pause();
#endif
    }
    return false;
  };
  if (spin()) return;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < kSpinMicroseconds)
    if (spin()) return;
  while (!done()) std::this_thread::yield();
}

/// One flag per thread: post(s) by thread s, wait(s) by another thread, which then sees
/// everything thread s wrote before post(s).
class TeamSignals {
 public:
  TeamSignals() = default;
  // Scratch, set before each use: a copy starts empty.
  TeamSignals(const TeamSignals&) {}
  TeamSignals& operator=(const TeamSignals&) { return *this; }
  TeamSignals(TeamSignals&&) noexcept = default;
  TeamSignals& operator=(TeamSignals&&) noexcept = default;
  ~TeamSignals() = default;

  /// Starts a use by a team of n. Not thread-safe: call before the parallel region, or
  /// where no other thread of the team can use it (in the serial part of a TeamBarrier).
  void reset(int n) {
    if (n > capacity_) {
      flags_ = std::make_unique<Flag[]>(static_cast<std::size_t>(n));  // all 0 < use_
      capacity_ = n;
    }
    ++use_;
  }
  void post(int s) { flags_[s].use.store(use_, std::memory_order_release); }
  void wait(int s) const {
    spin_until([&] { return flags_[s].use.load(std::memory_order_acquire) == use_; });
  }

 private:
  struct alignas(64) Flag {
    std::atomic<std::uint64_t> use{0};
  };
  std::unique_ptr<Flag[]> flags_;
  int capacity_ = 0;
  std::uint64_t use_ = 0;
};

/// One count per thread that only grows, posted by its thread and read by the others, with
/// the values of its last kValues posts: post(s, v, x) by thread s, then a thread that saw
/// reached(s, v) (or returned from wait(s, v)) sees everything thread s wrote before, and
/// value(s, v) gives x until thread s posts v + kValues. Keeping the readers within that
/// distance is the caller's part.
class TeamStamps {
 public:
  static constexpr int kValues = 4;
  TeamStamps() = default;
  // Scratch, set before each use: a copy starts empty.
  TeamStamps(const TeamStamps&) {}
  TeamStamps& operator=(const TeamStamps&) { return *this; }
  TeamStamps(TeamStamps&&) noexcept = default;
  TeamStamps& operator=(TeamStamps&&) noexcept = default;
  ~TeamStamps() = default;

  /// Starts a use by a team of n, every count at 0. Not thread-safe: call before the
  /// parallel region.
  void reset(int n) {
    if (n > capacity_) {
      slots_ = std::make_unique<Slot[]>(static_cast<std::size_t>(n));
      capacity_ = n;
    }
    for (int s = 0; s < n; ++s) slots_[s].count.store(0, std::memory_order_relaxed);
  }
  void post(int s, std::uint64_t v, double x = 0.0) {
    slots_[s].value[v % kValues] = x;
    slots_[s].count.store(v, std::memory_order_release);
  }
  [[nodiscard]] bool reached(int s, std::uint64_t v) const {
    return slots_[s].count.load(std::memory_order_acquire) >= v;
  }
  void wait(int s, std::uint64_t v) const {
    spin_until([&] { return reached(s, v); });
  }
  [[nodiscard]] double value(int s, std::uint64_t v) const { return slots_[s].value[v % kValues]; }

 private:
  struct alignas(64) Slot {
    std::atomic<std::uint64_t> count{0};
    double value[kValues] = {};
  };
  std::unique_ptr<Slot[]> slots_;
  int capacity_ = 0;
};

/// A barrier for a team whose last thread to arrive runs serial() first: the others go on
/// once it returns, and see everything written before the barrier and in serial().
class TeamBarrier {
 public:
  TeamBarrier() = default;
  // Between uses the count is 0 and only the generation differs: a copy starts anew.
  TeamBarrier(const TeamBarrier&) {}
  TeamBarrier& operator=(const TeamBarrier&) { return *this; }
  ~TeamBarrier() = default;

  /// Called by each of the n threads of a team; serial() runs on the last to arrive.
  template <class F>
  void arrive_and_wait(int n, F&& serial) {
    const std::uint64_t g = gen_.load(std::memory_order_acquire);  // cannot move before all arrive
    if (count_.fetch_add(1, std::memory_order_acq_rel) + 1 == n) {
      count_.store(0, std::memory_order_relaxed);
      serial();
      gen_.store(g + 1, std::memory_order_release);
      return;
    }
    spin_until([&] { return gen_.load(std::memory_order_acquire) != g; });
  }

 private:
  alignas(64) std::atomic<int> count_{0};
  alignas(64) std::atomic<std::uint64_t> gen_{0};
};

}  // namespace runout::core
