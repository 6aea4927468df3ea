#pragma once
// A batch of transect runs (`runout map`: the scenario's transects and those of every
// ensemble member) spread over the ranks of an MPI job, round robin in job order
// (app/batch/ranks.hpp). Each job runs as `runout run` runs a transect: pack, settle,
// trigger, run out, then envelopes.csv, transect.json and the rest into its folder. A job
// whose folder holds a finished result with the same inputs (run::finished_with) is reused;
// a checkpoint with the same inputs is continued. A job that fails is reported and the
// others still run. Each transect's numbers depend only on its inputs and the thread count,
// so the results are the same whichever rank runs a job.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/run/transect_setup.hpp"
#include "app/scenario/scenario.hpp"

namespace runout::batch {

struct TransectJob {
  std::string label;  ///< for messages: "malin-axis", "member 2 (bond_strength_factor=0.7) malin-axis"
  std::shared_ptr<const scenario::Scenario> scenario;
  run::TransectInput input;
  std::filesystem::path dir;  ///< its results folder
};

struct JobOutcome {
  bool ok = false;
  bool reused = false;  ///< a finished result with the same inputs was there
  bool ran_here = false;
  int rank = 0;         ///< the rank that ran (or reused) it
  double wall_s = 0.0;  ///< wall time of the run on that rank [s] (0 when reused)
  std::string error;    ///< why not ok
};

/// Waits until every rank has its list (which may have been made from the files there),
/// runs the jobs this rank owns, then waits for every rank. Returns on rank 0 the outcome of
/// every job (in job order), on the other ranks only their own (the rest default: not ok).
/// `quiet` drops the progress lines (stage changes and a line every 10 s, on stderr, prefixed
/// with the rank when there are several).
std::vector<JobOutcome> run_transect_jobs(const std::vector<TransectJob>& jobs, bool quiet);

}  // namespace runout::batch
