#pragma once
// Waits between the threads of one OpenMP team, lighter than its barrier: a region's entry
// and exit cost ~3.4 us on this project's 2-core machines and '#pragma omp barrier' ~1.7 us,
// against ~0.5 us for a spinning barrier (bench/RESULTS.md, run 15). Each object serves one
// use per reset(), called before the parallel region; a thread that has spun a while yields
// its core, for teams larger than the machine.
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>

namespace runout::core {

namespace team_sync_detail {
// Spins until ready(), yielding the core after the first 1024 tries.
template <class F>
void spin_until(F&& ready) {
  for (unsigned k = 0; !ready(); ++k)
    if (k >= 1024) std::this_thread::yield();
}
}  // namespace team_sync_detail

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

  /// Starts a use by a team of n. Not thread-safe: call before the parallel region.
  void reset(int n) {
    if (n > capacity_) {
      flags_ = std::make_unique<Flag[]>(static_cast<std::size_t>(n));  // all 0 < use_
      capacity_ = n;
    }
    ++use_;
  }
  void post(int s) { flags_[s].use.store(use_, std::memory_order_release); }
  void wait(int s) const {
    team_sync_detail::spin_until([&] { return flags_[s].use.load(std::memory_order_acquire) == use_; });
  }

 private:
  struct alignas(64) Flag {
    std::atomic<std::uint64_t> use{0};
  };
  std::unique_ptr<Flag[]> flags_;
  int capacity_ = 0;
  std::uint64_t use_ = 0;
};

/// A barrier that also hands every thread the largest of the values the threads bring.
class TeamMaxBarrier {
 public:
  TeamMaxBarrier() = default;
  // Scratch, set before each use: a copy starts empty.
  TeamMaxBarrier(const TeamMaxBarrier&) {}
  TeamMaxBarrier& operator=(const TeamMaxBarrier&) { return *this; }
  TeamMaxBarrier(TeamMaxBarrier&&) noexcept {}
  TeamMaxBarrier& operator=(TeamMaxBarrier&&) noexcept { return *this; }
  ~TeamMaxBarrier() = default;

  /// Starts a use by a team of up to n. Not thread-safe: call before the parallel region.
  void reset(int n) {
    if (n > capacity_) {
      values_ = std::make_unique<Slot[]>(static_cast<std::size_t>(n));
      capacity_ = n;
    }
    arrived_.store(0, std::memory_order_relaxed);
    ++use_;
  }
  /// Called once by each thread t = 0 .. nt-1 of the team (nt as the region has it, at most
  /// reset()'s n) with its value; returns, once all have arrived, the largest value (the
  /// same on every thread).
  double arrive_max(int t, int nt, double v) {
    values_[t].v = v;
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == nt)
      open_.store(use_, std::memory_order_release);
    else
      team_sync_detail::spin_until([&] { return open_.load(std::memory_order_acquire) == use_; });
    double m = values_[0].v;
    for (int s = 1; s < nt; ++s) m = std::max(m, values_[s].v);
    return m;
  }

 private:
  struct alignas(64) Slot {
    double v = 0.0;
  };
  std::unique_ptr<Slot[]> values_;
  int capacity_ = 0;
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<std::uint64_t> open_{0};
  std::uint64_t use_ = 0;
};

}  // namespace runout::core
