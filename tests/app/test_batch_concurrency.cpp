// How many transect runs a batch makes at once, and on how many threads each
// (batch::choose_concurrency, app/batch/transect_batch.hpp). The choice changes only the
// wall time and the memory (a transect's numbers do not depend on its thread count;
// tests/cli/map_jobs.sh checks the maps), so the facts here are the rule's own: never more
// runs than are pending, never more threads in all than given (one per run at least), never
// more runs than fit in 80 % of the memory when the count is left to the tool, and what a
// user asks for is kept.
#include <gtest/gtest.h>
#include <unistd.h>

#include "app/batch/transect_batch.hpp"

namespace {

using runout::batch::choose_concurrency;
constexpr double kGB = 1e9;

TEST(BatchConcurrency, AutoRunsOnePerThreadOnOneThreadEach) {
  // make demo's batch on a 2-core machine: 9 small runs.
  const auto c = choose_concurrency(0, 2, 9, 0.01 * kGB, 16 * kGB);
  EXPECT_EQ(c.jobs, 2);
  EXPECT_EQ(c.threads_per_job, 1);
  EXPECT_FALSE(c.memory_bound);
}

TEST(BatchConcurrency, ASingleRunGetsEveryThread) {
  const auto c = choose_concurrency(0, 4, 1, 0.01 * kGB, 16 * kGB);
  EXPECT_EQ(c.jobs, 1);
  EXPECT_EQ(c.threads_per_job, 4);
}

TEST(BatchConcurrency, NeverMoreThreadsInAllThanGiven) {
  for (int threads = 1; threads <= 9; ++threads)
    for (std::size_t pending = 0; pending <= 10; ++pending)
      for (int requested = 0; requested <= 4; ++requested) {
        const auto c = choose_concurrency(requested, threads, pending, 0.0, 0.0);
        EXPECT_GE(c.jobs, 1);
        EXPECT_LE(static_cast<std::size_t>(c.jobs), std::max<std::size_t>(pending, 1));
        EXPECT_GE(c.threads_per_job, 1);
        // One thread per run at least; beyond that, no more than the threads given.
        EXPECT_LE(c.jobs * c.threads_per_job, std::max(threads, c.jobs))
            << threads << " threads, " << pending << " pending, " << requested << " requested";
        if (requested == 0) {
          EXPECT_LE(c.jobs, threads);
        }
      }
}

TEST(BatchConcurrency, AutoKeepsTheRunsInEightyPercentOfTheMemory) {
  // 3 GB a run, 10 GB available: 8 GB hold 2 runs (2.67 rounded down), on 4 threads each.
  const auto c = choose_concurrency(0, 8, 9, 3 * kGB, 10 * kGB);
  EXPECT_EQ(c.jobs, 2);
  EXPECT_EQ(c.threads_per_job, 4);
  EXPECT_TRUE(c.memory_bound);
  // Less than one run's worth: still one run (it is the limits' job to refuse a run too
  // large, app/limits.hpp), with every thread.
  const auto one = choose_concurrency(0, 8, 9, 20 * kGB, 10 * kGB);
  EXPECT_EQ(one.jobs, 1);
  EXPECT_EQ(one.threads_per_job, 8);
  EXPECT_TRUE(one.memory_bound);
}

TEST(BatchConcurrency, AnExplicitCountIsKeptUpToThePendingRuns) {
  const auto c = choose_concurrency(3, 8, 9, 20 * kGB, 10 * kGB);  // memory short: as asked
  EXPECT_EQ(c.jobs, 3);
  EXPECT_EQ(c.threads_per_job, 2);
  EXPECT_FALSE(c.memory_bound);
  EXPECT_EQ(choose_concurrency(5, 2, 2, 0.0, 0.0).jobs, 2);
  // More runs than threads when asked: each still gets one.
  const auto over = choose_concurrency(4, 2, 9, 0.0, 0.0);
  EXPECT_EQ(over.jobs, 4);
  EXPECT_EQ(over.threads_per_job, 1);
}

TEST(BatchConcurrency, AvailableMemoryIsPositiveAndAtMostThePhysical) {
  // MemAvailable <= MemTotal; a unit misread (kB taken for MB, say) would exceed it.
  const double avail = runout::batch::available_memory_bytes();
  const double physical = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGESIZE));
  EXPECT_GT(avail, 0.0);
  EXPECT_LE(avail, physical);
}

}  // namespace
