#pragma once
// Work items split into one contiguous share per thread, with stealing. Each thread runs
// its own share from the front, in order, then takes what is left of the others' shares
// from their backs. On a quiet machine every thread does its own share (the same items on
// the same core step after step, so their data stay in its cache); when the host preempts
// one thread, the others finish its share instead of waiting for it at the barrier.
// Results do not depend on who runs an item as long as each item writes only its own data
// (the callers' rule: see Simulation::drift()).
#include <atomic>
#include <cstdint>
#include <memory>

namespace runout::core {

class TeamQueue {
 public:
  TeamQueue() = default;
  // Scratch, set before each use: a copy starts empty.
  TeamQueue(const TeamQueue&) {}
  TeamQueue& operator=(const TeamQueue&) { return *this; }
  TeamQueue(TeamQueue&&) noexcept = default;
  TeamQueue& operator=(TeamQueue&&) noexcept = default;
  ~TeamQueue() = default;

  /// Sets up n shares (one per thread of the team that will run them). Not thread-safe:
  /// call before the parallel region.
  void reset(int n) {
    if (n > capacity_) {
      shares_ = std::make_unique<Share[]>(static_cast<std::size_t>(n));
      capacity_ = n;
    }
    count_ = n;
  }
  /// Share s holds the items [first, last). Not thread-safe: before the parallel region.
  void set(int s, std::uint32_t first, std::uint32_t last) {
    shares_[s].range.store(pack(first, last), std::memory_order_relaxed);
  }
  /// Runs body(s, item) for the items of share `own` in ascending order, then for those left
  /// in the other shares, from their backs. Called by every thread of the team, each with
  /// its own share; returns when no share has items left.
  template <class F>
  void run(int own, F&& body) {
    if (own < count_)
      for (std::uint32_t k; take<false>(own, k);) body(own, k);
    for (int d = 1; d < count_; ++d) {
      const int s = (own + d) % count_;
      for (std::uint32_t k; take<true>(s, k);) body(s, k);
    }
  }
 private:
  // [first, last) packed in one word, so that a take from either end is one compare-and-swap.
  struct alignas(64) Share {
    std::atomic<std::uint64_t> range{0};
  };
  static std::uint64_t pack(std::uint32_t first, std::uint32_t last) {
    return static_cast<std::uint64_t>(first) | (static_cast<std::uint64_t>(last) << 32);
  }
  // Takes the first item of share s (or its last, FromBack) into k; false when it is empty.
  template <bool FromBack>
  bool take(int s, std::uint32_t& k) {
    std::atomic<std::uint64_t>& a = shares_[s].range;
    std::uint64_t r = a.load(std::memory_order_relaxed);
    for (;;) {
      const auto first = static_cast<std::uint32_t>(r), last = static_cast<std::uint32_t>(r >> 32);
      if (first >= last) return false;
      const std::uint64_t left = FromBack ? pack(first, last - 1) : pack(first + 1, last);
      if (a.compare_exchange_weak(r, left, std::memory_order_acq_rel)) {
        k = FromBack ? last - 1 : first;
        return true;
      }
    }
  }
  std::unique_ptr<Share[]> shares_;
  int capacity_ = 0, count_ = 0;
};

}  // namespace runout::core
