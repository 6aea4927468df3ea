#pragma once
// A wait of one thread of an OpenMP team for another, where a barrier would hold up all of
// them: on this project's 2-core machines a region's entry and exit cost ~3.4 us, a barrier
// in it ~1.6 us more, a post and wait ~0.4 us (bench/team_sync_cost.cpp, bench/RESULTS.md).
// One use per reset(), called before the parallel region; a thread that has spun a while
// yields its core, for teams larger than the machine.
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>

namespace runout::core {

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
    for (unsigned k = 0; flags_[s].use.load(std::memory_order_acquire) != use_; ++k)
      if (k >= 1024) std::this_thread::yield();
  }

 private:
  struct alignas(64) Flag {
    std::atomic<std::uint64_t> use{0};
  };
  std::unique_ptr<Flag[]> flags_;
  int capacity_ = 0;
  std::uint64_t use_ = 0;
};

}  // namespace runout::core
