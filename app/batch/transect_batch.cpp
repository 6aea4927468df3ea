#include "app/batch/transect_batch.hpp"

#include <chrono>
#include <cstdio>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/batch/ranks.hpp"
#include "app/output_files.hpp"
#include "app/run/run_outputs.hpp"
#include "app/run/run_transect.hpp"

namespace runout::batch {

namespace {

// Each message is one line in one write (fmt::print), not several: the ranks of an MPI job
// share stderr, and with one write per piece their lines were interleaved mid-line.
JobOutcome run_one(const TransectJob& job, const std::string& prefix, bool quiet) {
  JobOutcome out;
  out.ran_here = true;
  const std::string head = prefix + job.label;
  try {
    nlohmann::json done;
    if (run::finished_with(job.dir, run::run_digest(*job.scenario, job.input.id), done)) {
      if (!quiet) fmt::print(stderr, "{}: finished earlier with the same inputs, reused\n", head);
      out.ok = out.reused = true;
      return out;
    }
    if (!quiet) fmt::print(stderr, "{}: not simulated yet (or with other inputs): running it\n", head);
    app::make_output_dir(job.dir);
    run::RunControl rc;
    rc.resume = true;  // a checkpoint with the same inputs is continued
    auto last = std::chrono::steady_clock::now();
    rc.progress = [&](const run::Progress& p) {
      if (quiet) return;
      const auto now = std::chrono::steady_clock::now();
      if (p.stage != "running") {
        fmt::print(stderr, "{}: {}\n", head, p.stage);
      } else if (std::chrono::duration<double>(now - last).count() >= 10.0) {
        fmt::print(stderr, "{}: t = {:.1f} of {:.0f} s\n", head, p.t_s, p.duration_s);
        last = now;
      }
    };
    const run::TransectRun r = run::run_transect(*job.scenario, job.input, job.dir, rc);
    run::write_transect_outputs(*job.scenario, r, job.dir);
    std::error_code ec;
    std::filesystem::remove(job.dir / "checkpoint.h5", ec);
    out.ok = true;
    out.wall_s = r.wall_s;
    if (!quiet)
      fmt::print(stderr, "{}: {} particles, {:.1f} s simulated ({}), {:.1f} s wall\n", head,
                 r.slope.particles.size(), r.simulated_s, r.stop_reason, r.wall_s);
  } catch (const std::exception& e) {
    out.error = e.what();
    fmt::print(stderr, "runout: {} failed: {}\n", head, e.what());
  }
  return out;
}

}  // namespace

std::vector<JobOutcome> run_transect_jobs(const std::vector<TransectJob>& jobs, bool quiet) {
  const Ranks r = ranks();
  const std::string prefix = r.size > 1 ? fmt::format("[rank {}/{}] ", r.rank, r.size) : "";
  // No rank writes before every rank has made its list. Callers list from the files there
  // (`runout map` leaves out a line whose envelopes.csv was made elsewhere: no
  // transect.json beside it), and a rank that started late once found the envelopes.csv
  // another rank had just written, before its transect.json, and left that line out: the
  // lists differed (CI of fcecd1f: job 3 reported to rank 0, which had 3 jobs; reproduced
  // by holding rank 0 back 300 ms, gone with this barrier).
  barrier();
  std::vector<JobOutcome> out(jobs.size());
  nlohmann::json mine = nlohmann::json::array();
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (!r.owns(i)) continue;
    out[i] = run_one(jobs[i], prefix, quiet);
    out[i].rank = r.rank;
    mine.push_back({{"job", i}, {"ok", out[i].ok}, {"reused", out[i].reused},
                    {"wall_s", out[i].wall_s}, {"error", out[i].error}});
  }
  // Every rank's outcomes to rank 0 (this also waits for every rank to finish its jobs).
  const std::vector<std::string> all = gather_to_root(mine.dump());
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (static_cast<int>(k) == r.rank) continue;
    for (const auto& j : nlohmann::json::parse(all[k])) {
      const auto i = j.at("job").get<std::size_t>();
      if (i >= out.size())  // the lists differ: a bug, not bad input
        throw std::logic_error(fmt::format("rank {} reported job {} of a batch of {} on rank 0: the ranks "
                                           "listed different jobs", k, i, out.size()));
      JobOutcome& o = out[i];
      o.ok = j.at("ok");
      o.reused = j.at("reused");
      o.wall_s = j.at("wall_s");
      o.error = j.at("error");
      o.rank = static_cast<int>(k);
    }
  }
  return out;
}

}  // namespace runout::batch
