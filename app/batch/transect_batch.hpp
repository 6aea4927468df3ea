#pragma once
// A batch of transect runs (`runout run`: a scenario's transects; `runout map`: the
// scenario's mapped lines and those of every ensemble member; `runout study`: every
// variant's) spread over the ranks of an MPI job, round robin in job order
// (app/batch/ranks.hpp), and on each rank several at once, each on threads of its own
// (choose_concurrency()), handed out in job order as runs finish. Each job packs, settles,
// triggers and runs out a transect, then writes envelopes.csv, transect.json and the rest
// into its folder. With JobControl::reuse (map and study always, run with --resume) a job
// whose folder holds a finished result with the same inputs (run::finished_with) is reused
// and a checkpoint with the same inputs is continued. A job that fails is reported and the
// others still run. Each transect's numbers depend only on its inputs and the thread count,
// so the results are the same whichever rank or worker runs a job, and however many run at
// once.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/run/transect_setup.hpp"
#include "app/scenario/scenario.hpp"

namespace runout::batch {

struct TransectJob {
  std::string label;  ///< for messages: "malin-axis", "member 2 (bond_strength_factor=0.7) malin-axis"
  std::shared_ptr<const scenario::Scenario> scenario;
  run::TransectInput input;
  std::filesystem::path dir;  ///< its results folder
};

/// How a batch's jobs run. The defaults are `runout map`'s and `runout study`'s; `runout run`
/// sets them from its options.
struct JobControl {
  /// A finished result with the same inputs is reused and a checkpoint with them continued;
  /// false (`runout run` without --resume): every job runs from the start.
  bool reuse = true;
  double checkpoint_every_s = -1.0;   ///< run::RunControl: < 0 = the scenario's [s of wall time]
  std::uint64_t stop_after_steps = 0; ///< run::RunControl: stop and checkpoint (tests of --resume)
};

struct JobOutcome {
  bool ok = false;
  bool reused = false;  ///< a finished result with the same inputs was there
  bool stopped = false; ///< stopped by JobControl::stop_after_steps, checkpoint written (not ok)
  bool ran_here = false;
  int rank = 0;         ///< the rank that ran (or reused) it
  double wall_s = 0.0;  ///< wall time of the run on that rank [s] (0 when reused)
  std::string error;    ///< why not ok
  /// Its transect.json (written or reused), on the rank that ran it; null otherwise.
  nlohmann::json result;
};

/// How many of a rank's transect runs go at once, and on how many OpenMP threads each.
struct Concurrency {
  int jobs = 1;             ///< runs at once
  int threads_per_job = 1;  ///< OpenMP threads of each run
  bool memory_bound = false;  ///< fewer runs at once than the threads allow: memory
};

/// The runs at once for `pending` runs to make on `threads` OpenMP threads. `requested` > 0:
/// that many (at most `pending`); 0 (auto): one per thread, at most `pending`, and no more
/// than fit in 80 % of `available_bytes` at `job_bytes` each (the largest run's estimate;
/// at least one). Each run gets threads / jobs threads, at least 1. A transect's numbers do
/// not depend on its thread count, so this changes only the wall time (and the memory).
Concurrency choose_concurrency(int requested, int threads, std::size_t pending, double job_bytes,
                               double available_bytes);

/// Memory the system can give without swapping [bytes]: MemAvailable of /proc/meminfo, else
/// the free physical pages.
double available_memory_bytes();

/// Waits until every rank has its list (which may have been made from the files there),
/// runs the jobs this rank owns, then waits for every rank. Returns on rank 0 the outcome of
/// every job (in job order), on the other ranks only their own (the rest default: not ok).
/// `quiet` drops the progress output on stderr: stage changes, and while a run goes a bar on
/// a terminal when one job runs at a time in one process, else a line every 10 s (prefixed
/// with the rank when there are several). `requested_jobs`: the runs at once on this rank
/// (choose_concurrency(); 0 = auto) on the caller's OpenMP threads (omp_get_max_threads());
/// what was used goes to `used` when given.
std::vector<JobOutcome> run_transect_jobs(const std::vector<TransectJob>& jobs, bool quiet,
                                          int requested_jobs, Concurrency* used = nullptr,
                                          const JobControl& control = {});

}  // namespace runout::batch
